// The sheath's shape: a smooth planar curve whose total bending equals φ.
// Pure geometry (no DOM), so node --test can check it. The physics (tension
// along the cable) comes from the core; this file only draws where it goes.

const DEG = Math.PI / 180;

/**
 * The turning program of a sheath with total bending `phiDeg`: a list of
 * `{turnDeg, straight}` pieces. Up to 360° it is an S (up φ/4, down φ/2,
 * up φ/4), so both ends point the same way; above 360° a full loop is added
 * in the middle for every extra turn, so the picture shows the loops.
 */
export function turningProgram(phiDeg) {
  const phi = Math.max(0, phiDeg);
  const loops = phi > 360 ? Math.ceil((phi - 360) / 360) : 0;
  const s = phi - 360 * loops;
  // Long straight ends, short middles: the bends stay compact between the
  // pulleys whatever φ is.
  const pieces = [{ straight: 2 }, { turnDeg: s / 4 }, { straight: 0.3 }, { turnDeg: -s / 2 }];
  for (let i = 0; i < loops; i++) pieces.push({ turnDeg: -360 });
  pieces.push({ straight: 0.3 }, { turnDeg: s / 4 }, { straight: 2 });
  return pieces;
}

/**
 * Samples of the sheath from `from` to `to` (points {x, y}), each with
 * `bend`: the absolute bending accumulated from the start, in degrees. The
 * curve is built by turtle steps and then mapped onto the two ends by a
 * rotation and a scale, which keep every bending angle.
 */
export function sheathPath(phiDeg, from, to, samplesPerTurn = 48) {
  const pts = [{ x: 0, y: 0, bend: 0 }];
  let x = 0;
  let y = 0;
  let heading = 0;
  let bend = 0;
  const radius = 0.35; // of a straight piece's length
  for (const piece of turningProgram(phiDeg)) {
    if (piece.straight) {
      const n = 8;
      for (let i = 0; i < n; i++) {
        x += (piece.straight / n) * Math.cos(heading);
        y += (piece.straight / n) * Math.sin(heading);
        pts.push({ x, y, bend });
      }
    } else if (piece.turnDeg) {
      const turn = piece.turnDeg * DEG;
      const n = Math.max(2, Math.ceil((Math.abs(piece.turnDeg) / 360) * samplesPerTurn));
      const step = turn / n;
      for (let i = 0; i < n; i++) {
        heading += step;
        bend += Math.abs(step) / DEG;
        x += radius * Math.abs(step) * Math.cos(heading);
        y += radius * Math.abs(step) * Math.sin(heading);
        pts.push({ x, y, bend });
      }
    }
  }
  // Similarity transform: (0,0) → from, (x, y) → to.
  const span = Math.hypot(x, y) || 1;
  const scale = Math.hypot(to.x - from.x, to.y - from.y) / span;
  const rot = Math.atan2(to.y - from.y, to.x - from.x) - Math.atan2(y, x);
  const c = Math.cos(rot) * scale;
  const s = Math.sin(rot) * scale;
  return pts.map((p) => ({ x: from.x + c * p.x - s * p.y, y: from.y + s * p.x + c * p.y, bend: p.bend }));
}

/** The total absolute turning of a polyline, in degrees. */
export function totalBending(points) {
  let total = 0;
  for (let i = 2; i < points.length; i++) {
    const a = Math.atan2(points[i - 1].y - points[i - 2].y, points[i - 1].x - points[i - 2].x);
    const b = Math.atan2(points[i].y - points[i - 1].y, points[i].x - points[i - 1].x);
    let d = b - a;
    while (d > Math.PI) d -= 2 * Math.PI;
    while (d < -Math.PI) d += 2 * Math.PI;
    total += Math.abs(d);
  }
  return total / DEG;
}
