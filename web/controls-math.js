// Pure helpers for the generated controls: slider positions for wide ranges
// and the number text a control shows. No DOM here.

/** Positions a slider has: 0 … SLIDER_STEPS. */
export const SLIDER_STEPS = 1000;

/**
 * True when a range spans so many steps that a linear slider could not
 * reach the small values (k4 runs to 10⁶ in steps of 10).
 */
export function isWide(kind) {
  return (kind.max - kind.min) / kind.step > 20000;
}

/** Slider position (0 … SLIDER_STEPS) for `value`; cubic for wide ranges. */
export function toSlider(kind, value) {
  const span = kind.max - kind.min;
  if (span <= 0) return 0;
  let u = Math.min(1, Math.max(0, (value - kind.min) / span));
  if (isWide(kind)) u = Math.cbrt(u);
  return Math.round(u * SLIDER_STEPS);
}

/** The value at slider position `pos`, snapped to the parameter's step. */
export function fromSlider(kind, pos) {
  let u = Math.min(1, Math.max(0, pos / SLIDER_STEPS));
  if (isWide(kind)) u = u * u * u;
  const raw = kind.min + u * (kind.max - kind.min);
  const snapped = kind.min + Math.round((raw - kind.min) / kind.step) * kind.step;
  const clamped = Math.min(kind.max, Math.max(kind.min, snapped));
  // Strip binary noise from the snap (0.30000000000000004 → 0.3).
  return Number(clamped.toPrecision(12));
}
