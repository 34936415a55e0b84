#!/usr/bin/env bash
# Bridge CPU and DDS receive -> WebSocket send latency beside the ASSIST components at 1 kHz each, one Foxglove client.
set -u
cd "$(dirname "$0")/.."
./build/tools/duet/duet launch deployments/assist_components.yaml --all-hosts --domain 167 --duration 40 > /tmp/m_launch.log 2>&1 &
L=$!
sleep 6
./build/tools/duet/duet view --deployment deployments/assist_reach.yaml --domain 167 --port 18770 --duration 22 --status-period 5 > /tmp/m_view.log 2>&1 &
V=$!
sleep 3
node tests/js/view_client.mjs ws://127.0.0.1:18770 15 count > /tmp/m_client.log 2>&1 &
C=$!
sleep 2
t0=$(awk '{print $14+$15}' /proc/$V/stat)
sleep 10
t1=$(awk '{print $14+$15}' /proc/$V/stat)
hz=$(getconf CLK_TCK)
echo "bridge CPU over 10 s: $(( (t1 - t0) * 100 / hz / 10 )) % of one core"
wait $C; cat /tmp/m_client.log
wait $V; tail -3 /tmp/m_view.log
kill $L 2>/dev/null; wait $L 2>/dev/null
