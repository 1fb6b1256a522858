# One pod that merges the sidecars of all shards into the batch report
# (`mocon batch-report`), printed to its log and kept on the volume.
#   kubectl apply -f docs/k8s/batch-report-job.yaml
#   kubectl wait --for=condition=complete job/mocon-batch-report && kubectl logs job/mocon-batch-report
apiVersion: batch/v1
kind: Job
metadata:
  name: mocon-batch-report
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      securityContext: { runAsUser: 1000, runAsGroup: 1000, fsGroup: 1000 }
      containers:
        - name: report
          image: mocon:0.1.0
          imagePullPolicy: IfNotPresent
          command: ["sh", "-c"]
          args: ["node /opt/mocon/bin/mocon.js batch-report /data/out --manifest /data/manifest.txt | tee /data/out/REPORT.md"]
          volumeMounts:
            - { name: data, mountPath: /data }
      volumes:
        - name: data
          persistentVolumeClaim: { claimName: mocon-data }
