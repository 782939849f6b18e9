# settler on Debian 12, in two stages (docker/test-image.sh builds and checks it with podman):
#   build    the compilers and -dev packages; builds (the portable default: baseline x86-64,
#            kernels dispatched at run time, so the image runs on any x86-64 node) and runs the
#            tests that need no Slurm cluster and no browser
#   runtime  the binary, the shared libraries it loads (docker/runtime-packages.sh) and the
#            examples; its default command is the main job, listening on 0.0.0.0:8080 inside
#            the container (writes still need the token, STATE/api-token), state in /state
#   docker build -f docker/Dockerfile -t settler --build-arg SETTLER_COMMIT=$(git describe --always --dirty) .
#   docker run --rm -p 8080:8080 -v settler-state:/state settler
#   docker run --rm -v settler-state:/state settler settler status --state /state
FROM debian:12 AS build
ARG SETTLER_COMMIT=unknown
ENV DEBIAN_FRONTEND=noninteractive SETTLER_COMMIT=${SETTLER_COMMIT}
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends \
      cmake ninja-build g++ pkg-config libhwy-dev libfmt-dev libcli11-dev nlohmann-json3-dev \
      libeigen3-dev libhdf5-dev hdf5-tools libsqlite3-dev libmicrohttpd-dev libxxhash-dev \
      libcpp-httplib-dev libgtest-dev curl python3-h5py python3-pandas python3-matplotlib \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DSETTLER_WERROR=ON > build.log \
    && cmake --build build -j"$(nproc)" >> build.log \
    && build/cli/settler --version
# Every test but the Slurm cluster's and the browser's (neither is in this image).
RUN if ctest --test-dir build -j"$(nproc)" --output-on-failure --timeout 900 \
         -E 'test_slurm|^Browser\.' > ctest.log 2>&1; then tail -3 ctest.log; \
    else tail -80 ctest.log; exit 1; fi
RUN mkdir -p /out && cp build/cli/settler /out/ && bash docker/runtime-packages.sh /out/settler > /out/packages

FROM debian:12 AS runtime
ENV DEBIAN_FRONTEND=noninteractive
COPY --from=build /out/packages /tmp/packages
RUN apt-get update -qq && xargs -a /tmp/packages apt-get install -y -qq --no-install-recommends \
    && rm -rf /var/lib/apt/lists/* /tmp/packages
COPY --from=build /out/settler /usr/local/bin/settler
COPY examples /opt/settler/examples
WORKDIR /opt/settler
VOLUME /state
EXPOSE 8080
# The main job: the small default campaign, served on every interface of the container.
CMD ["settler", "serve", "--state", "/state", "--submit", "examples/default-campaign.json", \
     "--host", "0.0.0.0", "--port", "8080"]
