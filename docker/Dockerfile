# fcs node-set image: Debian 12 (bookworm), the project's own dependency script
# and its Release build, nothing else. Build it from the repository root:
#   docker compose -f docker/compose.yaml build
#   (or: docker build -f docker/Dockerfile -t fcs:latest .)
# The build context is the repository root; what it leaves out is in
# docker/Dockerfile.dockerignore (see that file for why it is not a root .dockerignore).
#
# Single stage on purpose: the nodes link the shared libraries that
# install_deps.sh installs (Fast DDS, yaml-cpp, spdlog, ...), so the runtime
# image is the build image. The checkout lives at /fcs, which is also the
# compiled-in default config directory of every node (/fcs/config).
FROM debian:bookworm

# install_deps.sh first, alone: its layer (the apt packages) stays cached
# while the sources change.
COPY launch_scripts/install_deps.sh /fcs/launch_scripts/install_deps.sh
WORKDIR /fcs
# (the rm only drops apt's package lists, which the image does not need)
RUN bash launch_scripts/install_deps.sh && rm -rf /var/lib/apt/lists/*

COPY . /fcs
# build.sh honours these two: a Release build into /fcs/build, so the node
# binaries are /fcs/build/nodes/fcs_*_node and /fcs/build/nodes/fcs_record.
ENV FCS_BUILD_TYPE=Release FCS_BUILD_DIR=build
# Extra CMake options for build.sh. The image needs the nodes only, so the
# tests and benchmarks are off by default; --build-arg FCS_CMAKE_ARGS= builds everything.
ARG FCS_CMAKE_ARGS="-DFCS_BUILD_TESTS=OFF -DFCS_BUILD_BENCH=OFF"
RUN bash launch_scripts/build.sh ${FCS_CMAKE_ARGS}

ENV PATH=/fcs/build/nodes:/fcs/build/nodes/sim:$PATH
# docker/compose.yaml picks the node binary per service (its command). Run on
# its own, the image flies the paper scenario in-process and prints the table.
CMD ["/fcs/build/nodes/sim/fcs_sim", "run", "--scenario", "paper", "--ekf", "both", "--out", "/tmp/fcs_sim"]
