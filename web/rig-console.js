// The hardware panel's raw CAN console (the last 200 frames both ways, in
// hex and in words, pausable and exportable) and its loop-period
// histogram with the missed-deadline count. The worker sends the frames
// and the counts; the meaning of each frame comes from the Rust core
// (bowden_rig::lk::describe).

import { cssVar } from './plots.js';

const $ = (id) => document.getElementById(id);

/** How many frames the console keeps, as the session's log does. */
export const CONSOLE_LEN = 200;

/** The console's frames as CSV: `seq,t_s,dir,frame,meaning`. */
export function consoleCsv(frames) {
  const quote = (s) => `"${String(s).replaceAll('"', '""')}"`;
  const rows = frames.map((f) => [f.seq, f.t, f.dir, f.frame, quote(f.meaning)].join(','));
  return ['seq,t_s,dir,frame,meaning', ...rows].join('\n') + '\n';
}

/** Wires the console; `add(frames)` takes what the worker sent. */
export function setupCanConsole(download) {
  let frames = [];
  let shown = [];
  const body = $('rig-console-rows');
  const pause = $('rig-console-pause');
  const count = $('rig-console-count');
  function render() {
    shown = frames.slice();
    body.replaceChildren(
      ...shown
        .slice()
        .reverse()
        .map((f) => {
          const tr = document.createElement('tr');
          tr.className = f.dir;
          for (const text of [f.t.toFixed(4), f.dir === 'tx' ? '→ bus' : '← bus', f.frame, f.meaning]) {
            const td = document.createElement('td');
            td.textContent = text;
            tr.append(td);
          }
          return tr;
        }),
    );
    count.textContent = `${shown.length} frames${pause.checked ? ', paused' : ''}`;
    $('rig-console').dataset.frames = String(shown.length);
  }
  let queued = false;
  pause.addEventListener('change', render);
  $('rig-console-export').addEventListener('click', () => download('bowden-can-frames.csv', consoleCsv(shown), 'text/csv'));
  return {
    add(more) {
      // A new connection numbers its frames from 0 again.
      if (frames.length > 0 && more.length > 0 && more[0].seq <= frames[frames.length - 1].seq) frames = [];
      frames = frames.concat(more).slice(-CONSOLE_LEN);
      if (pause.checked || queued || !$('rig-console').open) return;
      queued = true;
      requestAnimationFrame(() => {
        queued = false;
        render();
      });
    },
    render,
  };
}

/** Draws the loop-period histogram and says the counts beside it. */
export function periodHistogram(jitter) {
  const canvas = $('rig-histogram');
  const bins = jitter.histogram;
  const ratio = devicePixelRatio || 1;
  const w = canvas.clientWidth || 320;
  const h = canvas.clientHeight || 90;
  canvas.width = Math.round(w * ratio);
  canvas.height = Math.round(h * ratio);
  const ctx = canvas.getContext('2d');
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  ctx.clearRect(0, 0, w, h);
  const top = Math.max(1, ...bins);
  const bw = w / bins.length;
  for (let i = 0; i < bins.length; i++) {
    // A log scale: one late period in thousands still shows.
    const share = bins[i] === 0 ? 0 : Math.log1p(bins[i]) / Math.log1p(top);
    ctx.fillStyle = cssVar(i >= bins.length - 1 ? '--error' : i >= 4 ? '--bd' : '--accent');
    ctx.fillRect(i * bw + 1, h - 14 - share * (h - 18), bw - 2, share * (h - 18));
  }
  ctx.fillStyle = cssVar('--fg-muted');
  ctx.font = '10px system-ui, sans-serif';
  ctx.fillText('0', 1, h - 2);
  ctx.textAlign = 'right';
  ctx.fillText(`|period − h|, 0.5 ms bins; last ≥ ${(bins.length - 1) * 0.5} ms`, w - 1, h - 2);
  const missed = jitter.skipped ?? 0;
  $('rig-missed').textContent = `${jitter.n ?? 0} periods, ${missed} missed deadline${missed === 1 ? '' : 's'}, p99 ${jitter.p99Ms == null ? '—' : `${jitter.p99Ms.toFixed(2)} ms`} late`;
  canvas.dataset.periods = String(bins.reduce((a, b) => a + b, 0));
  $('rig-missed').dataset.missed = String(missed);
}
