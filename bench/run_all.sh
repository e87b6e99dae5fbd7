#!/usr/bin/env bash
# Every benchmark of docs/benchmarks.md, on each lavapipe generation there is (the system's,
# and Mesa 25 from scripts/setup_lavapipe25.sh), in one command. Results (JSON and the
# tables) go to the build tree: build/bench-results/ (BUILD_DIR to change the build).
#   bash bench/run_all.sh
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build}
out=$build/bench-results
mkdir -p "$out"
rm -f "$out"/cold_start-*.jsonl
[ -f "$build/paper_random.onnx" ] || /usr/bin/python3 tools/export_onnx.py --arch paper --out "$build/paper_random.onnx"
mesa25=${VKSERVO_MESA25_DIR:-$PWD/.deps/mesa-25}
drivers=(mesa22)
[ -f "$mesa25/env.sh" ] && drivers+=(mesa25)
for driver in "${drivers[@]}"; do
  (
    [ "$driver" = mesa25 ] && source "$mesa25/env.sh"
    for model in "$build/paper_random.onnx" models/paper-w025.onnx; do
      "$build/apps/vkservo" tune --model "$model" > "$out/tune-$driver-$(basename "$model" .onnx).txt"
    done
    "$build/bench/vkservo_bench_kernels" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
      --benchmark_out="$out/kernels-$driver.json" --benchmark_out_format=json > /dev/null
    for model in "$build/paper_random.onnx" models/paper-w025.onnx; do
      /usr/bin/python3 -m bench.cold_start --model "$model" --vkservo "$build/apps/vkservo" >> "$out/cold_start-$driver.jsonl"
      VKSERVO_BENCH_MODEL=$model "$build/bench/vkservo_bench_end_to_end" --benchmark_repetitions=5 \
        --benchmark_report_aggregates_only=true --benchmark_out_format=json \
        --benchmark_out="$out/end_to_end-$driver-$(basename "$model" .onnx).json" > /dev/null
    done
  )
done
for width in 1.0 0.25; do /usr/bin/python3 -m bench.pytorch_peer --width $width; done > "$out/pytorch.jsonl"
for f in "$out"/*.json; do /usr/bin/python3 tools/bench_table.py "$f" > "${f%.json}.md"; done
/usr/bin/python3 tools/plot_bench.py "$out" "$out/layers.png"
echo "bench: results in $out"
