// A plain-JavaScript loop of the rigid model's closed loop: what a web
// developer would write to simulate one Table I cell, with the same steps as
// the Rust core's `run` for `model=rigid`, `ctrl=twisting`,
// `obs=sto_explicit` or `sto_implicit`: a quantised encoder with Gaussian
// noise, sample-time jitter, the super-twisting observer (15) at h, the
// twisting law (13) with the feedback linearisation (11), the torque clamp,
// the backward difference, and the rigid plant (9) in 0.1 ms sub-steps with
// Coulomb friction, stiction, the Stribeck fall and viscous friction, by the
// implicit set-valued step. It records the same nine columns.
//
// It is a yardstick for docs/BENCHMARKS.md, not a second simulator: it uses
// Math's functions (not libm's) and its own random numbers, so its bits
// differ; `referenceCheck` in wasm_bench.mjs runs it beside the core with no
// noise and no jitter and requires the two trajectories to agree closely.

/** The scenario's numbers, read from a `Sim` by key. */
export function rigidScenario(get) {
  const n = (k) => Number(get(k));
  return {
    durS: n('dur_s'), hS: n('h_ms') * 1e-3, plantDtS: n('plant_dt_ms') * 1e-3,
    refRad: (n('ref_deg') * Math.PI) / 180,
    phiRad: (n('phi_deg') * Math.PI) / 180, mu: n('mu'), f0: n('f0_n'),
    rm: n('rm_m'), rs: n('rs_m'), im: n('im_kgm2') + n('rotor_kgm2'), is: n('is_kgm2'),
    imModel: n('im_kgm2'), pretension: n('pretension_n'), preFriction: n('pre_friction'),
    coulomb0: n('coulomb0_nm'), visc0: n('visc0_nms_per_rad'), visc1: n('visc1_nms_per_rad'),
    stictionRatio: n('stiction_ratio'), stribeck: n('stribeck_rad_s'),
    phiRefRad: ((get('phi_ref_src') === 'true' ? n('phi_deg') : n('phi_ref_deg')) * Math.PI) / 180,
    muRef: n('mu_ref'),
    l1: n('l1'), l2: n('l2'), alpha: n('alpha'),
    k1: n('k1'), k2: n('k2'), k3: n('k3'), k4: n('k4'),
    implicit: get('obs') === 'sto_implicit',
    perRad: get('gain_units') === 'deg' ? 180 / Math.PI : 1,
    inputPerRad: get('obs_input') === 'law' ? 1 : (get('gain_units') === 'deg' ? 180 / Math.PI : 1),
    cpr: n('cpr'), noise: n('noise_counts'), jitterS: n('jitter_ms') * 1e-3, seed: n('seed'),
    tauMax: n('tau_max_nm'), ampsPerNm: 1 / (n('kt_nm_per_a') * n('gear')),
  };
}

/** Standard normals from a xorshift generator, two at a time (Box–Muller). */
function normals(seed) {
  let s = BigInt.asUintN(64, BigInt(seed) * 0x9e3779b97f4a7c15n + 1n);
  let spare = null;
  const uniform = () => {
    s ^= s << 13n; s = BigInt.asUintN(64, s); s ^= s >> 7n; s ^= s << 17n; s = BigInt.asUintN(64, s);
    return Number(s >> 11n) / 2 ** 53;
  };
  return () => {
    if (spare !== null) { const z = spare; spare = null; return z; }
    const u1 = 1 - uniform();
    const r = Math.sqrt(-2 * Math.log(u1));
    const a = 2 * Math.PI * uniform();
    spare = r * Math.sin(a);
    return r * Math.cos(a);
  };
}

const sigPow = (x, p) => (x === 0 ? 0 : Math.sign(x) * Math.abs(x) ** p);

/** One run: the nine columns, as Float64Arrays. */
export function runRigid(c) {
  const periods = Math.round(c.durS / c.hS);
  const substeps = Math.max(1, Math.ceil(c.hS / c.plantDtS - 1e-9));
  const gain = Math.exp(c.mu * c.phiRad);
  const inertia = c.im + (c.rm / c.rs) * c.is * gain;
  const coulomb = c.f0 * (gain - 1) * c.rm
    + (1 - 1 / gain) * c.preFriction * 2 * c.pretension * c.rs + c.coulomb0;
  const stick = c.stictionRatio * coulomb;
  const viscous = c.visc0 + (c.visc1 * c.phiRad) / (2 * Math.PI);
  const inertiaModel = c.imModel + (c.rm / c.rs) * c.is * Math.exp(c.muRef * c.phiRefRad);
  const q = c.cpr > 0 ? (2 * Math.PI) / c.cpr : 0;
  const noise = normals(c.seed);
  const jitter = normals(c.seed + 1);
  const cols = Array.from({ length: 9 }, () => new Float64Array(periods + 1));
  const [tCol, refCol, thCol, tmCol, posCol, velCol, bdCol, tauCol, iCol] = cols;

  let theta = 0; let omega = 0;
  let x1 = 0; let x2 = 0; let prevY = null; let offset = 0;
  for (let k = 0; k <= periods; k += 1) {
    // The encoder.
    const n = c.noise > 0 ? c.noise * noise() : 0;
    const y = q > 0 ? Math.floor(theta / q + n) * q : theta + (n * 2 * Math.PI) / 8192;
    // Backward difference and the observer's estimate for this sample.
    const vBd = prevY === null ? 0 : (y - prevY) / c.hS;
    prevY = y;
    const yu = y * c.perRad;
    const vHat = x2 / c.perRad;
    // The twisting law (13) in the law's units, made a torque by (11).
    const u = -c.l1 * sigPow(x2, c.alpha) - c.l2 * sigPow(yu - c.refRad * c.perRad, c.alpha / (2 - c.alpha));
    let tau = inertiaModel * u;
    tau = Number.isFinite(tau) ? Math.min(c.tauMax, Math.max(-c.tauMax, tau)) : 0;
    // The observer (15) moves on under the applied torque.
    const accel = (tau / inertiaModel) * c.inputPerRad;
    const h = c.hS;
    const posHat = x1 / c.perRad;
    if (c.implicit) {
      const bigA = 1 + h * c.k2 + h * h * c.k4;
      const b = yu - x1 - h * x2 - h * h * accel;
      const dead = h * h * c.k3;
      let e = 0; let vs = 0;
      if (Math.abs(b) <= dead) {
        vs = dead > 0 ? b / dead : 0;
      } else {
        const cc = Math.abs(b) - dead; const qq = h * c.k1;
        const sq = (2 * cc) / (qq + Math.sqrt(qq * qq + 4 * bigA * cc));
        e = Math.sign(b) * sq * sq; vs = Math.sign(b);
      }
      x2 += h * (accel + c.k3 * vs + c.k4 * e);
      x1 = yu - e;
    } else {
      const e = yu - x1;
      const nx1 = x1 + h * (x2 + c.k1 * sigPow(e, 0.5) + c.k2 * e);
      x2 += h * (accel + c.k3 * Math.sign(e) + c.k4 * e);
      x1 = nx1;
    }
    tCol[k] = k * h; refCol[k] = c.refRad; thCol[k] = theta; tmCol[k] = (theta * c.rs) / c.rm;
    posCol[k] = posHat; velCol[k] = vHat; bdCol[k] = vBd; tauCol[k] = tau; iCol[k] = tau * c.ampsPerNm;
    if (k === periods) break;
    // Sample-time jitter: the plant runs in real time to the next sample.
    let dt = h / substeps;
    if (c.jitterS > 0) {
      const next = Math.min(0.45 * h, Math.max(-0.45 * h, c.jitterS * jitter()));
      dt = (h + next - offset) / substeps;
      offset = next;
    }
    // The rigid plant (9): implicit Euler with set-valued Coulomb friction.
    for (let j = 0; j < substeps; j += 1) {
      const a = inertia / dt;
      const qq = a * omega + tau;
      if (Math.abs(qq) <= stick) {
        omega = 0;
      } else {
        const x = omega / c.stribeck;
        const slide = Math.min(coulomb + (stick - coulomb) * Math.exp(-x * x), Math.abs(qq));
        omega = (qq - Math.sign(qq) * slide) / (a + viscous);
      }
      theta += dt * omega;
    }
  }
  return cols;
}
