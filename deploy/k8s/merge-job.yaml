# Merges the shards of deploy/k8s/montecarlo-job.yaml into /data/mc/all once that Job is
# complete (Kubernetes has no dependency between Jobs: apply this after `kubectl wait`).
# The shards passed are those of /data/mc/shard0..9 that exist, so a missing one is named;
# an unfinished one is refused, naming it. Exit 0 when /data/mc/all holds the batch.
apiVersion: batch/v1
kind: Job
metadata:
  name: erector-mc-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
      - name: merge
        image: erector:latest
        workingDir: /erector
        command:
        - sh
        - -c
        - |
          dirs=$(for i in $(seq 0 9); do [ -e /data/mc/shard$i ] && echo /data/mc/shard$i; done)
          erector merge $dirs --out /data/mc/all
          rc=$?
          if [ $rc -le 1 ] && grep -q '"complete": true' /data/mc/all/summary.json; then
            exit 0
          fi
          exit $((rc == 0 ? 1 : rc))
        resources:
          requests: {cpu: "1", memory: 256Mi}
          limits: {memory: 1Gi}
        volumeMounts:
        - {name: data, mountPath: /data}
      volumes:
      - name: data
        persistentVolumeClaim: {claimName: erector-data}
