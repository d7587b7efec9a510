# The shared volume every shard writes its directory to and the merge reads from
# (ReadWriteMany: the shards' pods run on several nodes at once). A 10 000-run Monte Carlo
# without --traces needs a few MB.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: erector-data
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 1Gi
