// The hardware panel's jog: a live target slider and step buttons. The
// session (bowden_rig's RigSession::start_jog) owns the target, its range
// inside the angle limits and the ramp to it, and runs every safety rule of
// a run; this file renders the snapshot's jog and sends what the user asks.

const $ = (id) => document.getElementById(id);

/**
 * The jog controls; `send(msg)` posts to the rig worker, `begin()` starts
 * the jog as a recorded run.
 */
export function rigJog(send, begin) {
  const start = $('rig-jog-start');
  const slider = $('rig-jog-target');
  const down = $('rig-jog-down');
  const up = $('rig-jog-up');
  const readout = $('rig-jog-readout');
  let dragging = false;

  start.addEventListener('click', begin);
  down.addEventListener('click', () => send({ type: 'jogStep', steps: -1 }));
  up.addEventListener('click', () => send({ type: 'jogStep', steps: 1 }));
  // Every move of the slider is a new target: the ramp makes it gentle.
  slider.addEventListener('input', () => send({ type: 'target', deg: Number(slider.value) }));
  slider.addEventListener('pointerdown', () => (dragging = true));
  slider.addEventListener('pointerup', () => (dragging = false));
  slider.addEventListener('blur', () => (dragging = false));

  /** Renders the session's snapshot. */
  function render(snapshot) {
    const can = snapshot?.actions ?? {};
    const jog = snapshot?.jog ?? null;
    start.disabled = !can.jog;
    for (const control of [slider, down, up]) control.disabled = !can.target;
    $('rig-jog').dataset.jogging = String(jog !== null);
    if (!jog) {
      down.textContent = '− step';
      up.textContent = '+ step';
      readout.textContent = snapshot?.lastRunWasJog && snapshot?.stop ? 'Not jogging: the jog stopped.' : 'Not jogging.';
      return;
    }
    // Degrees made from the session's radians, to a micro-degree: 170, not
    // 169.99999999999997.
    const text = (deg) => String(Math.round(deg * 1e6) / 1e6);
    slider.min = text(jog.minDeg);
    slider.max = text(jog.maxDeg);
    slider.step = text(jog.stepDeg);
    // The user's hand on the slider wins over a snapshot a few ms old.
    if (!dragging && document.activeElement !== slider) slider.value = text(jog.targetDeg);
    const step = jog.stepDeg.toFixed(jog.stepDeg < 1 ? 1 : 0);
    down.textContent = `−${step}°`;
    up.textContent = `+${step}°`;
    slider.setAttribute('aria-valuetext', `${jog.targetDeg.toFixed(1)} degrees`);
    // A minus sign, not a hyphen.
    const deg = (x, digits) => `${x.toFixed(digits).replace(/^-/, '−')}°`;
    readout.textContent = `target ${deg(jog.targetDeg, 1)}, reference ${deg(jog.refDeg, 1)} (allowed ${deg(jog.minDeg, 0)} to ${deg(jog.maxDeg, 0)})`;
    readout.dataset.target = String(jog.targetDeg);
  }

  return { render };
}
