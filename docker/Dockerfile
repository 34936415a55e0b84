# SPDX-License-Identifier: Apache-2.0
# Duet on Debian 12: every `duet` verb and component, as a non-root user. The compose files of
# `duet deploy render --image duet:latest` run it with host networking (DDS discovery as on bare metal).
#
#   docker build -f docker/Dockerfile -t duet:latest .          # or: podman build -f docker/Dockerfile -t duet:latest .
#   docker run --rm --network host duet:latest sim /usr/share/duet/deployments/mobile_pouring.yaml --until-task-done
#   docker run --rm --network host -v $PWD/bags:/bags duet:latest record -a -o /bags/run.mcap
#   docker run --rm --network host --entrypoint duet_arm duet:latest /usr/share/duet/config/components/assist/arm_left.yaml
#
# The build stage compiles from source (tests and benchmarks off). With --build-arg DUET_PREBUILT=build-minimal it
# instead takes the binaries of a tests-off build already made on a Debian 12 host (`scripts/bootstrap minimal`):
# the same binaries, without installing the toolchain again — what CI does (scripts/container image).
FROM debian:12 AS build
ARG DUET_PREBUILT=
WORKDIR /src
COPY scripts/packages.txt scripts/packages.txt
RUN if [ -z "$DUET_PREBUILT" ]; then \
      apt-get update \
      && grep -v -E '^\s*(#|$)' scripts/packages.txt | grep -v -E '^(clang|libclang-rt-14-dev|podman|podman-compose|runc|debootstrap|chromium)$' \
         | xargs apt-get install -y --no-install-recommends \
      && rm -rf /var/lib/apt/lists/*; \
    fi
COPY . .
RUN mkdir -p /out \
 && if [ -z "$DUET_PREBUILT" ]; then \
      cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release -DDUET_BUILD_TESTS=OFF -DDUET_BUILD_BENCH=OFF \
      && cmake --build /build -j"$(nproc)" && src=/build; \
    else src="$DUET_PREBUILT"; fi \
 && for b in tools/duet/duet components/arm/duet_arm components/base_odometry/duet_base_odometry \
             components/human_perception/duet_human_perception components/planner/duet_planner \
             components/emulators/duet_fri_emulator components/emulators/duet_kobuki_emulator \
             components/emulators/duet_natnet_emulator components/mujoco_world/duet_mujoco_world; do \
      install -m 0755 "$src/$b" /out/; \
    done \
 && if command -v strip >/dev/null; then strip /out/*; fi

FROM debian:12
# Only what the binaries link (ldd → dpkg -S); gnuplot (the demo's plots) and ddsperf are left out to keep the
# image small: the demo then writes its CSV and gnuplot script without the PNGs.
RUN apt-get update && apt-get install -y --no-install-recommends \
      libprotobuf32 libyaml-cpp0.7 liburdfdom-model3.0 libconsole-bridge1.0 libtinyxml2-9 \
      libfastrtps2.9 libfastcdr1 libddsc0debian iceoryx libzstd1 liblz4-1 libmujoco2.2.2 \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/* /var/log/* \
 && useradd --create-home --uid 1000 --shell /usr/sbin/nologin duet
COPY --from=build /out/ /usr/local/bin/
COPY config /usr/share/duet/config
COPY deployments /usr/share/duet/deployments
COPY tools/view/www /usr/share/duet/www
ENV DUET_SOURCE_DIR=/usr/share/duet
USER duet
WORKDIR /home/duet
ENTRYPOINT ["duet"]
