// The morph player of TugCanvas (moved out of tug_canvas.js unchanged): a morph path from
// Python (trait "morph_path": weights, points and step count) played at MORPH_FPS frames per
// second, paused and resumed with the play button, or scrubbed frame by frame with the range
// input. Each frame is shown through showFrame(points, weights) and its weights sent with
// sendWeights(final); data-playing, data-morph-index and data-morph-steps expose the state.
import { decode, decodeData } from "./codec.js";

export const MORPH_FPS = 30;

export function createMorphPlayer({ root, scrub, bPlay, showFrame, sendWeights }) {
  let morph = null; // {weights: Float64Array (steps*nD), points: Float32Array, steps, nD, index}
  let playing = false;
  let playRaf = 0;
  let playStart = 0;

  function showMorphFrame(i) {
    if (!morph) return;
    const k = Math.max(0, Math.min(morph.steps - 1, i | 0));
    morph.index = k;
    const n = morph.points.length / morph.steps;
    showFrame(
      Float64Array.from(morph.points.subarray(k * n, (k + 1) * n)),
      Float64Array.from(morph.weights.subarray(k * morph.nD, (k + 1) * morph.nD)),
    );
    scrub.value = String(k);
    root.dataset.morphIndex = String(k);
  }

  function playTick(t) {
    playRaf = 0;
    if (!playing || !morph) return;
    const i = Math.floor(((t - playStart) / 1000) * MORPH_FPS);
    showMorphFrame(i);
    sendWeights(false);
    if (i >= morph.steps - 1) {
      stopPlay();
      sendWeights(true);
      return;
    }
    playRaf = requestAnimationFrame(playTick);
  }

  function startPlay() {
    if (!morph) return;
    const from = morph.index && morph.index < morph.steps - 1 ? morph.index : 0;
    playing = true;
    playStart = performance.now() - (from / MORPH_FPS) * 1000;
    bPlay.textContent = "\u23f8";
    bPlay.setAttribute("aria-label", "Pause");
    root.dataset.playing = "1";
    if (!playRaf) playRaf = requestAnimationFrame(playTick);
  }

  function stopPlay() {
    if (playRaf) cancelAnimationFrame(playRaf);
    playRaf = 0;
    if (playing) {
      playing = false;
      bPlay.textContent = "\u25b6";
      bPlay.setAttribute("aria-label", "Play");
      root.dataset.playing = "0";
    }
  }

  const onPlay = () => {
    if (!playing) return startPlay();
    stopPlay();
    sendWeights(true);
  };
  let scrubRaf = 0;
  const onScrub = () => {
    stopPlay();
    showMorphFrame(Number(scrub.value));
    if (!scrubRaf)
      scrubRaf = requestAnimationFrame(() => {
        scrubRaf = 0;
        sendWeights(false);
      });
  };
  const onScrubEnd = () => sendWeights(true);

  function load(m) {
    stopPlay();
    if (!m) {
      morph = null;
      scrub.disabled = true;
      bPlay.disabled = true;
      scrub.max = "0";
      return;
    }
    const W = decode(m.weights);
    morph = { weights: W.data, nD: W.shape[1], points: decodeData(m.points), steps: m.steps };
    scrub.max = String(m.steps - 1);
    scrub.value = "0";
    scrub.disabled = false;
    bPlay.disabled = false;
    root.dataset.morphSteps = String(m.steps);
    startPlay();
  }

  return {
    load,
    stop: stopPlay,
    playing: () => playing,
    onPlay,
    onScrub,
    onScrubEnd,
    dispose() {
      if (scrubRaf) cancelAnimationFrame(scrubRaf);
      stopPlay();
    },
  };
}
