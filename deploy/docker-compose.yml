# gaia-server on the embedded default plus a Prometheus that scrapes its /metrics.
services:
  gaia-server:
    build:
      context: ..
      dockerfile: deploy/Dockerfile
    image: gaia-server:latest
    # Appended to the image's entrypoint: the browser viewer (docs/viewer.md) on :8080.
    command: ["--http-port", "8080"]
    ports:
      - "50051:50051"
      - "8080:8080"
    volumes:
      - gaia-data:/var/lib/gaia
    stop_signal: SIGTERM
    stop_grace_period: 30s
    healthcheck:
      test: ["CMD", "/usr/local/bin/gaia-healthcheck", "--addr", "127.0.0.1:50051"]
      interval: 10s
      timeout: 3s
      retries: 3
      start_period: 20s
  prometheus:
    image: prom/prometheus:v2.42.0
    command: ["--config.file=/etc/prometheus/prometheus.yml"]
    ports:
      - "9090:9090"
    volumes:
      - ./prometheus.yml:/etc/prometheus/prometheus.yml:ro
    depends_on:
      - gaia-server
volumes:
  gaia-data: {}
