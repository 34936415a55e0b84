# SPDX-License-Identifier: Apache-2.0
# Builds Duet on Debian 12 and runs any `duet` verb (later: any component).
#   docker build -f docker/Dockerfile -t duet:dev .
#   docker run --rm --network host duet:dev demo broom --out /tmp/broom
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
      libfastrtps2.9 libfastcdr1 libddsc0debian cyclonedds-tools gnuplot-nox \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /build/tools/duet/duet /usr/local/bin/duet
COPY config /usr/share/duet/config
ENV DUET_SOURCE_DIR=/usr/share/duet
ENTRYPOINT ["duet"]
