// The sheath drawing bends by exactly φ, ends where it should, and loops above 360°.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { sheathPath, totalBending, turningProgram } from '../../web/sheath.js';

test('the drawn sheath bends by the total angle phi', () => {
  for (const phi of [0, 45, 90, 180, 270, 360, 450, 540, 720]) {
    const pts = sheathPath(phi, { x: 10, y: 20 }, { x: 400, y: 60 });
    assert.ok(Math.abs(totalBending(pts) - phi) < 1, `${phi}: ${totalBending(pts)}`);
    assert.ok(Math.abs(pts.at(-1).bend - phi) < 1e-9);
  }
});

test('the sheath starts and ends at the pulleys', () => {
  const pts = sheathPath(180, { x: 10, y: 20 }, { x: 400, y: 60 });
  assert.ok(Math.hypot(pts[0].x - 10, pts[0].y - 20) < 1e-9);
  assert.ok(Math.hypot(pts.at(-1).x - 400, pts.at(-1).y - 60) < 1e-6);
});

test('above 360 degrees the program adds a full loop per extra turn', () => {
  const loops = (phi) => turningProgram(phi).filter((p) => p.turnDeg === -360).length;
  assert.equal(loops(360), 0);
  assert.equal(loops(361), 1);
  assert.equal(loops(720), 1);
  const net = turningProgram(500).reduce((a, p) => a + (p.turnDeg ?? 0), 0);
  assert.equal(net, -360);
});
