# gridnav's sweep as a Kubernetes indexed Job: the pod of completion index
# K (0 to 3, in $JOB_COMPLETION_INDEX) runs shard K+1 of 4 into /data/partK+1
# on a shared volume (the claim gridnav-data); then one merge of the four
# folders (docs/cluster.md). The spec comes from a ConfigMap made of
# examples/cluster/sweep.toml:
#
#   kubectl create configmap gridnav-sweep-spec --from-file=examples/cluster/sweep.toml
#   kubectl apply -f examples/cluster/job.yaml
#   kubectl wait --for=condition=complete --timeout=1h job/gridnav-sweep
#
# The image is yours: any image with gridnav at $GRIDNAV and a POSIX sh.
apiVersion: batch/v1
kind: Job
metadata:
  name: gridnav-sweep
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 4
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: gridnav:latest
          workingDir: /data
          env:
            - name: GRIDNAV
              value: gridnav
            - name: SPEC
              value: /spec/sweep.toml
          command:
            - sh
            - -c
            - 'I=$((JOB_COMPLETION_INDEX + 1)); "$GRIDNAV" sweep --spec "$SPEC" --no-timing --quiet --shard "$I/4" --out "part$I"'
          volumeMounts:
            - name: data
              mountPath: /data
            - name: spec
              mountPath: /spec
              readOnly: true
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: gridnav-data
        - name: spec
          configMap:
            name: gridnav-sweep-spec
