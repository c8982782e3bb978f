# A Kubernetes Indexed Job that renders one shot: pod i renders every N-th
# frame starting at frame i (finray reads JOB_COMPLETION_INDEX, and
# FINRAY_SHARD_COUNT, which must equal spec.completions), all into one
# ReadWriteMany volume. The image is any image with finray built in it at
# /finray (e.g. Debian 12 + `scripts/install-deps && make build`).
#
#   kubectl apply -f deploy/k8s/render-job.yaml
#   kubectl wait --for=condition=complete job/finray-tuna-swim --timeout=4h
apiVersion: batch/v1
kind: Job
metadata:
  name: finray-tuna-swim
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimitPerIndex: 2      # Kubernetes >= 1.28; a retried pod resumes with --skip-existing
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: finray
          image: finray:latest
          workingDir: /finray
          command:
            - build/app/finray
            - render
            - scenes/tuna_swim.json
            - --out
            - /frames/tuna_swim
            - --skip-existing
          env:
            - name: FINRAY_SHARD_COUNT
              value: "8"         # keep equal to spec.completions
          resources:
            requests:
              cpu: "8"
              memory: 4Gi
          volumeMounts:
            - name: frames
              mountPath: /frames
      volumes:
        - name: frames
          persistentVolumeClaim:
            claimName: finray-frames   # ReadWriteMany, shared by every pod
