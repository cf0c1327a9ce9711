// Latency statistics of a tug view, read by benchmarks/bench_browser.py from the page (ms):
// pointer event -> SVG updated (in the frame's callback), -> the next frame (after the paint),
// the browser's own input queueing, the tug step alone, pointer-up -> Python's echo.
// Pure bookkeeping, no DOM: each series keeps its last KEEP_LAST values.
export const KEEP_LAST = 5000;

export function createLatencyStats() {
  return {
    frames: 0, sends: 0, latencies: [], painted: [], dispatch: [], handled: [], handledPainted: [],
    step: [], upToEcho: [], trackPaint: false,
  };
}

// Append v to the series arr, dropping the oldest value beyond KEEP_LAST.
export function keep(arr, v) {
  arr.push(v);
  if (arr.length > KEEP_LAST) arr.shift();
}
