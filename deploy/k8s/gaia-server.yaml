# gaia-server on Kubernetes: a Deployment with native gRPC probes (GA since 1.27) and a preStop
# pause so endpoints update before SIGTERM drains the streams, a headless Service (Envoy resolves
# every pod, STRICT_DNS) and a PodDisruptionBudget. Identity affinity comes from Envoy hashing on
# x-avatar-id (deploy/envoy/envoy.yaml); the registry is per pod (emptyDir): an identity that
# lands on another pod is regenerated there from its spec.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: gaia-server
  labels: {app: gaia-server}
spec:
  replicas: 2
  selector:
    matchLabels: {app: gaia-server}
  template:
    metadata:
      labels: {app: gaia-server}
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
    spec:
      terminationGracePeriodSeconds: 60
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        fsGroup: 10001
      containers:
        - name: gaia-server
          image: registry.example.com/gaia-server:latest
          args: ["--port", "50051", "--metrics-port", "9464", "--data-dir", "/var/lib/gaia", "--max-streams", "8"]
          ports:
            - {name: grpc, containerPort: 50051}
            - {name: metrics, containerPort: 9464}
          resources:
            requests: {cpu: "2", memory: 1Gi}
            limits: {cpu: "2", memory: 2Gi}
          readinessProbe:
            grpc: {port: 50051, service: gaia.v1.AvatarService}
            periodSeconds: 5
          livenessProbe:
            grpc: {port: 50051}
            initialDelaySeconds: 10
            periodSeconds: 10
          lifecycle:
            preStop:
              exec:
                command: ["/bin/sleep", "5"]
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
          volumeMounts:
            - {name: data, mountPath: /var/lib/gaia}
      volumes:
        - name: data
          emptyDir: {}
---
apiVersion: v1
kind: Service
metadata:
  name: gaia-server
spec:
  clusterIP: None
  selector: {app: gaia-server}
  ports:
    - {name: grpc, port: 50051, targetPort: grpc}
---
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: gaia-server
spec:
  minAvailable: 1
  selector:
    matchLabels: {app: gaia-server}
---
# Scale on open streams per pod (gaia_streams_active), served to the HPA by prometheus-adapter
# (rule: seriesQuery 'gaia_streams_active{namespace!="",pod!=""}', metricsQuery
# 'avg(<<.Series>>{<<.LabelMatchers>>}) by (<<.GroupBy>>)').
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: gaia-server
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: gaia-server
  minReplicas: 2
  maxReplicas: 20
  metrics:
    - type: Pods
      pods:
        metric:
          name: gaia_streams_active
        target:
          type: AverageValue
          averageValue: "6"
