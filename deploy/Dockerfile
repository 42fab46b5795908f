# gaia-server image: a build stage that installs with the same script CI proves, builds and runs
# the tests, and a slim runtime stage with only the runtime libraries, a non-root user and the
# healthcheck. Build from the repository root:  docker build -f deploy/Dockerfile -t gaia-server .
FROM debian:bookworm AS build
WORKDIR /src
COPY . .
RUN bash deploy/install-deps.sh \
 && cmake --preset release \
 && cmake --build --preset release -j"$(nproc)" \
 && ctest --preset release \
 && install -D build/release/server/gaia-server /out/gaia-server \
 && install -D build/release/server/gaia-healthcheck /out/gaia-healthcheck \
 && install -D build/release/client/gaia-client /out/gaia-client

FROM debian:bookworm-slim AS runtime
RUN apt-get update -q \
 && apt-get install -y -q --no-install-recommends \
      libgrpc++1.51 libgrpc29 libprotobuf32 libabsl20220623 libopenimageio2.4 libzip4 zlib1g libssl3 \
      libprometheus-cpp-pull1.0 libprometheus-cpp-core1.0 libdnnl2 libzstd1 libgomp1 \
      libgoogle-glog0v6 libcholmod3 libcxsparse3 libatlas3-base \
      ca-certificates \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --home-dir /var/lib/gaia --create-home gaia
COPY --from=build /out/ /usr/local/bin/
# The face-api nets install-deps.sh fetched (npm, pinned by eval/package-lock.json): the default of
# gaia-server's --face-models, so identities can be made from photos (docs/photo.md).
COPY --from=build /usr/local/share/gaia/face-models/ /usr/local/share/gaia/face-models/
# The viewer page's npm JavaScript (fzstd, web/modules/package-lock.json): --web-modules' default.
COPY --from=build /usr/local/share/gaia/web-modules/ /usr/local/share/gaia/web-modules/
USER 10001
VOLUME ["/var/lib/gaia"]
# 50051 gRPC, 9464 /metrics, 8080 the browser viewer (off unless run with `--http-port 8080`;
# docs/viewer.md; the server refuses it together with --auth-tokens).
EXPOSE 50051 9464 8080
HEALTHCHECK --interval=10s --timeout=3s --start-period=20s \
  CMD ["/usr/local/bin/gaia-healthcheck", "--addr", "127.0.0.1:50051", "--service", "gaia.v1.AvatarService"]
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/local/bin/gaia-server", "--port", "50051", "--metrics-port", "9464", "--data-dir", "/var/lib/gaia"]
