# Envoy in front of the gaia-server pods: HTTP/2 both ways, consistent hashing (RING_HASH) on the
# x-avatar-id header the client sends, so an identity stays on the pod that caches it; route
# timeout 0s (streams are long-lived) and a stream idle timeout above the server's 10 s
# keepalive; gRPC health checks against gaia.v1.AvatarService.
static_resources:
  listeners:
    - name: grpc
      address:
        socket_address: {address: 0.0.0.0, port_value: 8080}
      filter_chains:
        - filters:
            - name: envoy.filters.network.http_connection_manager
              typed_config:
                "@type": type.googleapis.com/envoy.extensions.filters.network.http_connection_manager.v3.HttpConnectionManager
                stat_prefix: gaia
                codec_type: HTTP2
                stream_idle_timeout: 300s
                route_config:
                  name: gaia
                  virtual_hosts:
                    - name: gaia
                      domains: ["*"]
                      routes:
                        - match: {prefix: "/"}
                          route:
                            cluster: gaia_server
                            timeout: 0s
                            hash_policy:
                              - header: {header_name: x-avatar-id}
                http_filters:
                  - name: envoy.filters.http.router
                    typed_config:
                      "@type": type.googleapis.com/envoy.extensions.filters.http.router.v3.Router
  clusters:
    - name: gaia_server
      type: STRICT_DNS
      lb_policy: RING_HASH
      dns_lookup_family: V4_ONLY
      typed_extension_protocol_options:
        envoy.extensions.upstreams.http.v3.HttpProtocolOptions:
          "@type": type.googleapis.com/envoy.extensions.upstreams.http.v3.HttpProtocolOptions
          explicit_http_config:
            http2_protocol_options: {}
      load_assignment:
        cluster_name: gaia_server
        endpoints:
          - lb_endpoints:
              - endpoint:
                  address:
                    socket_address: {address: gaia-server, port_value: 50051}
      health_checks:
        - timeout: 2s
          interval: 5s
          unhealthy_threshold: 2
          healthy_threshold: 1
          grpc_health_check: {service_name: gaia.v1.AvatarService}
