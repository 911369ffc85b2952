// The animated drawing of the actuator: the motor pulley, the two sheaths
// bent by φ with the cables coloured by tension, the secondary pulley with
// its load arm and the reference as a ghost arm. It draws what the core
// computed; it computes no physics.

import { sheathPath } from './sheath.js';
import { cssVar } from './plots.js';

const DEG = Math.PI / 180;

/** Colour of a tension between 0 and `max`: blue (low) to red (high). */
function tensionColor(t, max) {
  const u = Math.min(1, Math.max(0, t / max));
  const hue = 210 - 210 * u;
  return `hsl(${hue.toFixed(0)} 80% 50%)`;
}

export class Mechanism {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.resize();
    new ResizeObserver(() => this.resize()).observe(canvas);
  }

  /**
   * The size of the drawing's text: `presenting` makes it larger. Text is
   * sized in CSS pixels, not in the drawing's units, so it does not shrink
   * with a narrow canvas and grows with the browser's zoom.
   */
  setPresenting(presenting) {
    this.presenting = presenting;
    this.resize();
  }

  /** A canvas font of `px` CSS pixels at a desk (weight `weight`). */
  font(weight, px) {
    return `${weight} ${(px * this.textScale).toFixed(2)}px system-ui, sans-serif`;
  }

  resize() {
    const ratio = window.devicePixelRatio || 1;
    const w = this.canvas.clientWidth || 960;
    // In drawing units (960 across), a CSS pixel is 960 / w of them. Text
    // keeps its CSS size down to a canvas of 480 px, then shrinks with it
    // so that labels stay inside the drawing.
    const perCss = 960 / Math.max(480, Math.min(w, 960));
    // Presenting makes the labels larger where the drawing has the room
    // (a projector's width); on a phone they keep the size that fits.
    this.textScale = perCss * (this.presenting && w >= 700 ? 1.45 : 1);
    // The main labels' size in CSS pixels, for tests and for the curious.
    this.canvas.dataset.labelPx = ((14 * this.textScale * w) / 960).toFixed(1);
    const h = Math.round((w * 380) / 960);
    this.canvas.width = Math.round(w * ratio);
    this.canvas.height = Math.round(h * ratio);
    this.scale = (w / 960) * ratio;
    if (this.lastFrame) this.draw(this.lastFrame);
  }

  /**
   * Draws one frame. `frame`: {phiDeg, thetaSDeg, thetaMDeg, refDeg, tauNm,
   * tauMaxNm, loadKg, armM, tension: {pull, ret}, tensionMaxN?, tSecs};
   * tensionMaxN fixes the colour scale (the run's largest tension).
   */
  draw(frame) {
    this.lastFrame = frame;
    const ctx = this.ctx;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    ctx.setTransform(this.scale, 0, 0, this.scale, 0, 0);
    const fg = cssVar('--fg');
    const halo = cssVar('--card');
    const muted = cssVar('--fg-muted');
    const main = { x: 190, y: 190 };
    const sec = { x: 740, y: 190 };
    const r = 58;

    // The motor behind the main pulley.
    ctx.fillStyle = cssVar('--motor');
    roundRect(ctx, main.x - 150, main.y - 42, 76, 84, 8);
    ctx.fill();
    ctx.fillStyle = cssVar('--card');
    // Part of the drawing: it scales with it, as far as it fits its box.
    ctx.font = `600 ${11 * Math.min(this.textScale, 1.2)}px system-ui, sans-serif`;
    ctx.textAlign = 'center';
    ctx.fillText('MG4005', main.x - 112, main.y - 4);
    ctx.fillText('10:1', main.x - 112, main.y + 12);
    // The shaft from the gearbox to the pulley.
    ctx.fillStyle = cssVar('--motor');
    ctx.fillRect(main.x - 74, main.y - 6, 74, 12);

    // Sheaths and cables.
    // The run's scale when given (the same for every frame), else this
    // frame's own.
    const maxT = frame.tensionMaxN ?? Math.max(20, ...frame.tension.pull, ...frame.tension.ret);
    // The pulling sheath bends away from the axis (mirrored about its chord),
    // and the returning one mirrors it about the axis.
    const top = main.y - r;
    const upper = sheathPath(frame.phiDeg, { x: main.x + 6, y: top }, { x: sec.x - 6, y: top }).map((p) => ({
      ...p,
      y: 2 * top - p.y,
    }));
    const lower = upper.map((p) => ({ ...p, y: 2 * main.y - p.y }));
    this.drawSheath(upper, frame.tension.pull, frame.phiDeg, maxT);
    this.drawSheath(lower, frame.tension.ret, frame.phiDeg, maxT);

    // Pulleys.
    this.drawPulley(main, r, frame.thetaMDeg);
    this.drawPulley(sec, r, frame.thetaSDeg);

    // Torque arrow around the main pulley.
    const share = Math.max(-1, Math.min(1, frame.tauNm / frame.tauMaxNm));
    if (Math.abs(share) > 0.01) {
      ctx.strokeStyle = cssVar('--torque');
      ctx.lineWidth = 4;
      ctx.beginPath();
      const start = -Math.PI / 2;
      const end = start + share * 1.6 * Math.PI;
      ctx.arc(main.x, main.y, r + 14, Math.min(start, end), Math.max(start, end));
      ctx.stroke();
      const tip = { x: main.x + (r + 14) * Math.cos(end), y: main.y + (r + 14) * Math.sin(end) };
      const dir = end + (share > 0 ? Math.PI / 2 : -Math.PI / 2);
      arrowHead(ctx, tip, dir, 9);
    }

    // The load arm (θ = 0 hangs down), the reference as a ghost.
    const arm = 60 + Math.min(1, frame.armM / 0.3) * 80;
    const end = (deg) => ({ x: sec.x + arm * Math.sin(deg * DEG), y: sec.y + arm * Math.cos(deg * DEG) });
    const ghost = end(frame.refDeg);
    ctx.setLineDash([6, 5]);
    ctx.strokeStyle = cssVar('--ref');
    ctx.lineWidth = 3;
    line(ctx, sec, ghost);
    ctx.setLineDash([]);
    const tip = end(frame.thetaSDeg);
    ctx.strokeStyle = fg;
    ctx.lineWidth = 6;
    ctx.lineCap = 'round';
    line(ctx, sec, tip);
    ctx.fillStyle = cssVar('--theta');
    ctx.beginPath();
    ctx.arc(tip.x, tip.y, 7 + 10 * Math.sqrt(Math.min(2, frame.loadKg) / 2), 0, 2 * Math.PI);
    ctx.fill();

    // Angle indicator: from the hanging position to θs.
    ctx.strokeStyle = cssVar('--theta');
    ctx.lineWidth = 2;
    ctx.beginPath();
    const a0 = Math.PI / 2;
    const a1 = Math.PI / 2 - frame.thetaSDeg * DEG;
    ctx.arc(sec.x, sec.y, r + 18, Math.min(a0, a1), Math.max(a0, a1));
    ctx.stroke();

    // Labels.
    ctx.fillStyle = fg;
    ctx.font = this.font(600, 14);
    ctx.textAlign = 'left';
    text(ctx, halo, `θs = ${frame.thetaSDeg.toFixed(1)}°`, sec.x + r + 28, sec.y - 40);
    ctx.fillStyle = muted;
    ctx.font = this.font(400, 13);
    text(ctx, halo, `θd = ${frame.refDeg.toFixed(1)}°`, sec.x + r + 28, sec.y - 40 + 20 * this.textScale);
    ctx.textAlign = 'center';
    ctx.fillText(`θm = ${frame.thetaMDeg.toFixed(1)}°`, main.x, main.y + r + 36);
    ctx.fillText(`τa = ${frame.tauNm.toFixed(2)} N·m`, main.x, main.y + r + 36 + 18 * this.textScale);
    ctx.fillStyle = fg;
    ctx.font = this.font(600, 14);
    text(ctx, halo, `φ = ${frame.phiDeg.toFixed(0)}° per sheath`, (main.x + sec.x) / 2, 8 + 14 * this.textScale);
    ctx.fillStyle = muted;
    ctx.font = this.font(400, 12);
    const pullIn = frame.tension.pull[0];
    const pullOut = frame.tension.pull.at(-1);
    const capstan = `pulling cable: F_in ${pullIn.toFixed(1)} N → F_out ${pullOut.toFixed(1)} N, by the capstan law (1)`;
    const short = `F_in ${pullIn.toFixed(1)} N → F_out ${pullOut.toFixed(1)} N (1)`;
    text(ctx, halo, ctx.measureText(capstan).width < 940 ? capstan : short, (main.x + sec.x) / 2, 22 + 18 * this.textScale);
    ctx.textAlign = 'left';
    ctx.fillText(`t = ${frame.tSecs.toFixed(3)} s`, 12, 366);
    this.drawLegend(maxT);
  }

  drawSheath(points, tension, phiDeg, maxT) {
    const ctx = this.ctx;
    ctx.lineJoin = 'round';
    ctx.lineCap = 'round';
    ctx.strokeStyle = cssVar('--sheath');
    ctx.lineWidth = 14;
    ctx.beginPath();
    points.forEach((p, i) => (i ? ctx.lineTo(p.x, p.y) : ctx.moveTo(p.x, p.y)));
    ctx.stroke();
    const n = tension.length;
    for (let i = 1; i < points.length; i++) {
      const u = phiDeg > 0 ? points[i].bend / phiDeg : i / (points.length - 1);
      const t = tension[Math.min(n - 1, Math.round(u * (n - 1)))];
      ctx.strokeStyle = tensionColor(t, maxT);
      ctx.lineWidth = 1.5 + 4 * Math.min(1, t / maxT);
      ctx.beginPath();
      ctx.moveTo(points[i - 1].x, points[i - 1].y);
      ctx.lineTo(points[i].x, points[i].y);
      ctx.stroke();
    }
  }

  drawPulley(c, r, angleDeg) {
    const ctx = this.ctx;
    ctx.fillStyle = cssVar('--pulley');
    ctx.strokeStyle = cssVar('--fg-muted');
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.arc(c.x, c.y, r, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
    ctx.strokeStyle = cssVar('--card');
    ctx.lineWidth = 3;
    for (let k = 0; k < 3; k++) {
      const a = angleDeg * DEG + (k * 2 * Math.PI) / 3 + Math.PI / 2;
      line(ctx, c, { x: c.x + (r - 8) * Math.cos(a), y: c.y + (r - 8) * Math.sin(a) });
    }
    ctx.fillStyle = cssVar('--fg-muted');
    ctx.beginPath();
    ctx.arc(c.x, c.y, 6, 0, 2 * Math.PI);
    ctx.fill();
  }

  drawLegend(maxT) {
    const ctx = this.ctx;
    const y = 358;
    // The label ends at the right edge; the colour bar sits left of it.
    ctx.font = this.font(400, 11);
    const label = `cable tension 0 – ${maxT.toFixed(0)} N`;
    const x = 954 - ctx.measureText(label).width - 106;
    for (let i = 0; i < 100; i++) {
      ctx.fillStyle = tensionColor((i / 99) * maxT, maxT);
      ctx.fillRect(x + i, y, 1, 8);
    }
    ctx.fillStyle = cssVar('--fg-muted');
    ctx.textAlign = 'left';
    ctx.fillText(label, x + 106, y + 8);
  }
}

/**
 * fillText on a halo of colour `halo` (the card's, read once per frame), so
 * that it is legible where a bent sheath runs under it, moved sideways as
 * needed to stay inside the 960-wide drawing.
 */
function text(ctx, halo, s, x, y) {
  const w = ctx.measureText(s).width;
  const left = ctx.textAlign === 'center' ? x - w / 2 : ctx.textAlign === 'right' ? x - w : x;
  const shift = Math.min(0, 954 - (left + w)) + Math.max(0, 6 - left);
  ctx.save();
  ctx.strokeStyle = halo;
  ctx.lineWidth = 4;
  ctx.lineJoin = 'round';
  ctx.strokeText(s, x + shift, y);
  ctx.restore();
  ctx.fillText(s, x + shift, y);
}

function line(ctx, a, b) {
  ctx.beginPath();
  ctx.moveTo(a.x, a.y);
  ctx.lineTo(b.x, b.y);
  ctx.stroke();
}

function arrowHead(ctx, tip, dir, size) {
  ctx.fillStyle = ctx.strokeStyle;
  ctx.beginPath();
  ctx.moveTo(tip.x + size * Math.cos(dir), tip.y + size * Math.sin(dir));
  ctx.lineTo(tip.x + size * Math.cos(dir + 2.4), tip.y + size * Math.sin(dir + 2.4));
  ctx.lineTo(tip.x + size * Math.cos(dir - 2.4), tip.y + size * Math.sin(dir - 2.4));
  ctx.fill();
}

function roundRect(ctx, x, y, w, h, r) {
  ctx.beginPath();
  ctx.moveTo(x + r, y);
  ctx.arcTo(x + w, y, x + w, y + h, r);
  ctx.arcTo(x + w, y + h, x, y + h, r);
  ctx.arcTo(x, y + h, x, y, r);
  ctx.arcTo(x, y, x + w, y, r);
  ctx.closePath();
}
