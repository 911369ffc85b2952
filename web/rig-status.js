// The hardware panel's status line: what the session's snapshot and the
// worker's last message mean in words. It reads the snapshot (state, stop
// kind and reason) and decides nothing about the motor.

/**
 * `say(text, alarm)` writes the line. `update(m, before)` takes the
 * worker's state message and the state before it.
 */
export function rigStatus(say) {
  let lostDetail = null;
  let lastSaid = 0;
  // What the page said when the last run ended, kept for when it closes.
  let lastStop = null;

  function update(m, before) {
    const state = m.state;
    const stop = m.snapshot?.stop;
    const jitter = m.jitter?.n > 0 ? `, period jitter p99 ${m.jitter.p99Ms.toFixed(2)} ms (max period ${m.jitter.maxPeriodMs.toFixed(1)} ms)` : '';
    const late = m.stats?.late_reads ? `, ${m.stats.late_reads} periods commanded late` : '';
    const stats = m.stats ? `; ${m.stats.replies} replies, ${m.stats.garbage_bytes} garbage bytes${late}` : '';
    if (m.event === 'disconnected') lostDetail = m.detail;
    if (state === 'running') lastStop = null;
    // Idle is said once, when it comes: the worker reports every few
    // periods while connected, and would overwrite what the page said
    // since (a reopened recording, say).
    if (state === 'idle' && before === 'idle' && m.event !== 'disconnected') return;
    if (m.event === 'disconnected' || (state === 'idle' && stop?.kind === 'disconnect')) {
      lastStop = { text: `The device disconnected (${lostDetail ?? 'unknown cause'}). Motor off was sent; the session is idle. The recording (${m.samples} samples) is kept.`, alarm: true };
      say(lastStop.text, true);
    } else if (stop && state === 'idle') {
      lastStop = { text: `Stopped: ${stop.reason}. Motor off was sent. ${m.samples} samples recorded${stats}.`, alarm: stop.kind === 'fault' };
      say(lastStop.text, lastStop.alarm);
    } else if (state === 'closed' && before !== 'closed' && lastStop) {
      // How the last run ended stays on screen.
      say(`${lastStop.text} The adapter is closed.`, lastStop.alarm);
    } else if (before !== state || performance.now() - lastSaid > 500) {
      // Routine updates at 2 Hz: every repaint of the page costs the loop's
      // two cores something.
      lastSaid = performance.now();
      const what = m.snapshot?.jog ? 'jogging' : state;
      say(`State: ${what}${state === 'running' ? ` (${m.samples} samples)` : ''}${stats}${jitter}.`);
    }
  }

  return {
    update,
    /** A new connection: no device lost yet. */
    reset() {
      lostDetail = null;
    },
  };
}
