# MoCon batch tracking as a Kubernetes Indexed Job (docs/batch.md):
# completions = number of shards; each pod gets JOB_COMPLETION_INDEX from
# Kubernetes and `--shard auto/8` turns it into shard i of 8. The pods never
# talk to each other: the shard of an input is sha256(its path relative to
# the manifest) mod 8. A pod that dies is retried (backoffLimitPerIndex) and
# skips what its earlier attempt completed. Change all three "8"s together.
apiVersion: batch/v1
kind: Job
metadata:
  name: mocon-batch
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8                # as many pods at once as you have cores to spare
  backoffLimitPerIndex: 3       # Kubernetes >= 1.29 (on by default from 1.29)
  maxFailedIndexes: 8
  podFailurePolicy:             # a pod evicted or preempted is rerun without using up a retry
    rules:
      - action: Ignore
        onPodConditions:
          - type: DisruptionTarget
  template:
    spec:
      restartPolicy: Never
      securityContext:          # the image runs as user node (1000)
        runAsUser: 1000
        runAsGroup: 1000
        fsGroup: 1000
      terminationGracePeriodSeconds: 30
      containers:
        - name: mocon
          image: mocon:0.1.0    # docker build -t mocon:0.1.0 . ; push it to your registry and name it here
          imagePullPolicy: IfNotPresent
          args: ["batch", "/data/manifest.txt", "--out", "/data/out", "--shard", "auto/8", "--workers", "1", "--quiet"]
          resources:            # one worker thread: one core (docs/batch.md, throughput)
            requests: { cpu: "1", memory: 1Gi }
            limits: { cpu: "1", memory: 2Gi }
          volumeMounts:
            - { name: data, mountPath: /data }
      volumes:
        - name: data
          persistentVolumeClaim: { claimName: mocon-data }
