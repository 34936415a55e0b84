# SPDX-License-Identifier: Apache-2.0
# Builds Duet on Debian 12 and runs any `duet` verb or component (the compose files of `duet deploy render` use it
# with host networking).
#   docker build -f docker/Dockerfile -t duet:latest .
#   docker run --rm --network host -v $PWD/out:/out duet:latest demo mobile_pouring --out /out/mobile_pouring
#   docker run --rm --network host -v $PWD/bags:/bags duet:latest record -a -o /bags/run.mcap
#   docker run --rm --network host --entrypoint duet_arm -v /opt/duet:/opt/duet:ro duet:latest /opt/duet/config/components/assist/arm_left.yaml
# NOTE: not built on the development machine (it has no Docker engine); the same steps run there through
# scripts/bootstrap, which installs the packages listed in scripts/packages.txt.
FROM debian:12 AS build
WORKDIR /src
COPY scripts/packages.txt scripts/packages.txt
RUN apt-get update \
 && grep -v -E '^\s*(#|$)' scripts/packages.txt | xargs apt-get install -y --no-install-recommends \
 && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release -DDUET_BUILD_TESTS=OFF -DDUET_BUILD_BENCH=OFF \
 && cmake --build /build -j"$(nproc)"

FROM debian:12
RUN apt-get update && apt-get install -y --no-install-recommends \
      libprotobuf32 libyaml-cpp0.7 liburdfdom-model3.0 libconsole-bridge1.0 libtinyxml2-9 \
      libfastrtps2.9 libfastcdr1 libddsc0debian cyclonedds-tools gnuplot-nox libzstd1 liblz4-1 \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /build/tools/duet/duet /build/components/arm/duet_arm \
     /build/components/base_odometry/duet_base_odometry \
     /build/components/human_perception/duet_human_perception /build/components/planner/duet_planner /usr/local/bin/
COPY config /usr/share/duet/config
COPY deployments /usr/share/duet/deployments
ENV DUET_SOURCE_DIR=/usr/share/duet
ENTRYPOINT ["duet"]
