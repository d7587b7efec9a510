# The Slurm array of deploy/slurm as a Kubernetes Indexed Job: 10 000 paper runs in 10
# shards, pod i running shard i/10 into /data/mc/shard<i> (JOB_COMPLETION_INDEX is i).
# Then deploy/k8s/merge-job.yaml (see the README, "Batches on a cluster").
#
# The image: `erector` on PATH and this repository's scenarios/ and models/ in /erector.
# --resume: a pod that is evicted or fails is replaced by one that keeps the runs its shard
# finished. Exit 0 when the shard is complete (erector's exit 1, some runs failing their
# criteria, is a result, not a failure to retry); bad input (exit 2) fails the whole Job.
# backoffLimitPerIndex needs Kubernetes 1.29 or later.
apiVersion: batch/v1
kind: Job
metadata:
  name: erector-mc
spec:
  completionMode: Indexed
  completions: 10
  parallelism: 10
  backoffLimitPerIndex: 3
  podFailurePolicy:
    rules:
    - action: FailJob
      onExitCodes:
        containerName: shard
        operator: In
        values: [2]
    - action: Ignore
      onPodConditions:
      - {type: DisruptionTarget, status: "True"}
  template:
    spec:
      restartPolicy: Never
      containers:
      - name: shard
        image: erector:latest
        workingDir: /erector
        command:
        - sh
        - -c
        - |
          i=$JOB_COMPLETION_INDEX
          erector montecarlo scenarios/paper.toml --runs 10000 --seed 1 --jobs 2 \
            --shard $i/10 --out /data/mc/shard$i --resume
          rc=$?
          if [ $rc -le 1 ] && grep -q '"complete": true' /data/mc/shard$i/summary.json; then
            exit 0
          fi
          exit $((rc == 0 ? 1 : rc))
        resources:
          requests: {cpu: "2", memory: 256Mi}
          limits: {memory: 512Mi}
        volumeMounts:
        - {name: data, mountPath: /data}
      volumes:
      - name: data
        persistentVolumeClaim: {claimName: erector-data}
