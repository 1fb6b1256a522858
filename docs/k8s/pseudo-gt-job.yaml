# CMA-ES pseudo ground truth for the prior (docs/pseudo-gt.md) as a
# Kubernetes Indexed Job, the same recipe as batch-job.yaml: each pod gets
# JOB_COMPLETION_INDEX and `--shard auto/8` takes every output file whose
# sha256(clip path, file index) mod 8 is that index. Pods never talk to each
# other; a retried pod skips the files its earlier attempt completed.
# Change all three "8"s together.
#   kubectl apply -f docs/k8s/data-pvc.yaml -f docs/k8s/pseudo-gt-job.yaml
#   kubectl wait --for=condition=complete --timeout=48h job/mocon-pseudo-gt
apiVersion: batch/v1
kind: Job
metadata:
  name: mocon-pseudo-gt
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimitPerIndex: 3
  maxFailedIndexes: 8
  podFailurePolicy:
    rules:
      - action: Ignore
        onPodConditions:
          - type: DisruptionTarget
  template:
    spec:
      restartPolicy: Never
      securityContext: { runAsUser: 1000, runAsGroup: 1000, fsGroup: 1000 }
      terminationGracePeriodSeconds: 60   # Ctrl-C semantics: finish the files in progress
      containers:
        - name: mocon
          image: mocon:0.1.0
          imagePullPolicy: IfNotPresent
          args: ["pseudo-gt", "/data/manifest.txt", "--out", "/data/pgt", "--mirror", "--shard", "auto/8", "--workers", "1", "--quiet"]
          resources:
            requests: { cpu: "1", memory: 1Gi }
            limits: { cpu: "1", memory: 2Gi }
          volumeMounts:
            - { name: data, mountPath: /data }
      volumes:
        - name: data
          persistentVolumeClaim: { claimName: mocon-data }
