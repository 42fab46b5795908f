# Prometheus for docker-compose: scrapes gaia-server's /metrics.
global:
  scrape_interval: 5s
scrape_configs:
  - job_name: gaia-server
    static_configs:
      - targets: ['gaia-server:9464']
