# Kubernetes: an Indexed Job of four pods (JOB_COMPLETION_INDEX 0..3) writing to a shared
# volume; kubernetes-merge-job.yaml merges once all four are done. The image holds the
# repository at /src and dxr-run on the PATH:
#   kubectl apply -f samples/ci/kubernetes-indexed-job.yaml
#   kubectl wait --for=condition=complete job/dxr-shards
#   kubectl apply -f samples/ci/kubernetes-merge-job.yaml
apiVersion: batch/v1
kind: Job
metadata:
  name: dxr-shards
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: registry.example/dxr-run:latest
          workingDir: /src
          command: ["bash", "-c", "samples/ci/shard.sh $((JOB_COMPLETION_INDEX + 1)) 4 /out"]
          volumeMounts:
            - name: out
              mountPath: /out
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: dxr-out
