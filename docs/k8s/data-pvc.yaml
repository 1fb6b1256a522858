# Shared storage for a MoCon batch: the data set, its manifest and the outputs
# (docs/batch.md). Every pod of the Job mounts it, so it must be
# ReadWriteMany (NFS, CephFS, a cloud file store …): set storageClassName to
# one your cluster offers.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: mocon-data
spec:
  accessModes: [ReadWriteMany]
  # storageClassName: nfs-client
  resources:
    requests:
      storage: 50Gi
