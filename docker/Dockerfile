# fcs node-set images, Debian 12 (bookworm). Three stages (docker/README.md):
#
#   dev      the full toolchain (launch_scripts/install_deps.sh) and the Release build of
#            the repository at /fcs, installed into /opt/fcs: for development
#   prebuilt the install tree of a build made outside the image (docker/stage.sh): the
#            build context is that tree, nothing is compiled
#   runtime  (the default target) Debian's slim base, the shared libraries the binaries link
#            (the packages docker/stage.sh found from them) and the binaries and config
#            at /opt/fcs, from dev or, with --build-arg FCS_BINARIES=prebuilt, from prebuilt
#
# From the repository root (BuildKit: it reads docker/Dockerfile.dockerignore and builds
# only the stages the target needs; --network host because the engine may have no bridge):
#   docker build --network host -f docker/Dockerfile -t fcs:latest .               # runtime, compiled here
#   docker build --network host -f docker/Dockerfile --target dev -t fcs:dev .     # the toolchain image
#   docker/stage.sh build /tmp/fcs-stage &&                                         # runtime, from build/
#     docker build --network host -f docker/Dockerfile --build-arg FCS_BINARIES=prebuilt -t fcs:latest /tmp/fcs-stage
#
# The installed executables find their config at /opt/fcs/share/fcs/config (next to bin/);
# docker/compose.yaml runs /opt/fcs/bin/<node>, which both dev and runtime have.

# dev or prebuilt: where the runtime stage takes /opt/fcs from.
ARG FCS_BINARIES=dev

FROM debian:bookworm AS dev
# install_deps.sh first, alone: its layer (the apt packages) stays cached while the
# sources change. --no-engine: the image has no use for the Docker engine packages that
# the engine test needs on a host (docker.io, docker-compose, debootstrap).
COPY launch_scripts/install_deps.sh /fcs/launch_scripts/install_deps.sh
WORKDIR /fcs
# (the rm only drops apt's package lists, which the image does not need)
RUN bash launch_scripts/install_deps.sh --no-engine && rm -rf /var/lib/apt/lists/*

COPY . /fcs
# build.sh honours these two: a Release build into /fcs/build.
ENV FCS_BUILD_TYPE=Release FCS_BUILD_DIR=build
# Extra CMake options for build.sh. The images need the executables only, so the tests
# and benchmarks are off by default; --build-arg FCS_CMAKE_ARGS= builds everything.
ARG FCS_CMAKE_ARGS="-DFCS_BUILD_TESTS=OFF -DFCS_BUILD_BENCH=OFF"
RUN bash launch_scripts/build.sh ${FCS_CMAKE_ARGS}
RUN bash docker/stage.sh build /opt/fcs
ENV PATH=/opt/fcs/bin:$PATH
CMD ["/opt/fcs/bin/fcs_sim", "run", "--scenario", "paper", "--ekf", "both", "--out", "/tmp/fcs_sim"]

# The context is an install tree made by docker/stage.sh BUILD_DIR TREE.
FROM scratch AS prebuilt
COPY . /opt/fcs

FROM ${FCS_BINARIES} AS binaries

FROM debian:bookworm-slim AS runtime
# The package list alone first: the apt layer stays cached while only the binaries change.
COPY --from=binaries /opt/fcs/share/fcs/runtime-packages /opt/fcs/share/fcs/runtime-packages
# The packages docker/stage.sh found from the binaries, without those they only recommend.
# (The slim base keeps their documentation, man pages and translations out; apt-get clean
# and the rm drop the downloaded packages and apt's lists, which the image does not need.)
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive xargs -a /opt/fcs/share/fcs/runtime-packages \
      apt-get install -y -qq --no-install-recommends \
 && apt-get clean && rm -rf /var/lib/apt/lists/*
COPY --from=binaries /opt/fcs/bin /opt/fcs/bin
COPY --from=binaries /opt/fcs/share /opt/fcs/share
ENV PATH=/opt/fcs/bin:$PATH
# docker/compose.yaml picks the node binary per service (its command). Run on its own,
# the image flies the paper scenario in-process and prints the table.
CMD ["/opt/fcs/bin/fcs_sim", "run", "--scenario", "paper", "--ekf", "both", "--out", "/tmp/fcs_sim"]
