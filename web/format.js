// Pure helpers for turning the core's SI columns and metrics into what the
// page shows. No DOM here, so node --test can check them.

const DEG_PER_RAD = 180 / Math.PI;

/** A new Float64Array with every radian value in degrees. */
export function toDegrees(radians) {
  const out = new Float64Array(radians.length);
  for (let i = 0; i < radians.length; i++) out[i] = radians[i] * DEG_PER_RAD;
  return out;
}

/** Units the page shows for each metric key of the core. */
export const METRIC_UNITS = Object.freeze({
  sse_deg: 'deg',
  overshoot_deg: 'deg',
  rise_time_s: 's',
  itae_deg_s: 'deg·s',
  joule_ma2s: 'mA²·s',
  sigma_obs_deg_s: 'deg/s',
  sigma_bd_deg_s: 'deg/s',
  mae_deg: 'deg',
  max_delay_s: 's',
});

/**
 * A metric for display: `digits` significant digits and its unit. Missing
 * values (a step that never reached 90 %) read as an em dash, not "NaN".
 */
export function formatMetric(key, value, digits = 4) {
  if (value === undefined || value === null || !Number.isFinite(value)) return '—';
  const unit = METRIC_UNITS[key] ?? '';
  const text = formatSignificant(value, digits);
  return unit ? `${text} ${unit}` : text;
}

/** `value` with `digits` significant digits, without exponent for ordinary magnitudes. */
export function formatSignificant(value, digits) {
  if (value === 0) return '0';
  const magnitude = Math.abs(value);
  if (magnitude >= 1e-4 && magnitude < 1e9) {
    const decimals = Math.max(0, digits - 1 - Math.floor(Math.log10(magnitude)));
    return value.toFixed(Math.min(decimals, 20));
  }
  return value.toExponential(digits - 1);
}
