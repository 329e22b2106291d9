# The merge after kubernetes-indexed-job.yaml's four shards (see there).
apiVersion: batch/v1
kind: Job
metadata:
  name: dxr-merge
spec:
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: registry.example/dxr-run:latest
          workingDir: /src
          command: ["bash", "-c", "samples/ci/merge.sh /out"]
          volumeMounts:
            - name: out
              mountPath: /out
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: dxr-out
