// The candleLight (gs_usb) link end to end in headless Chromium, over a fake
// navigator.usb whose device is the VirtualRig compiled to wasm behind its
// emulated gs_usb device: connect and configure, a step to 60°, unplug,
// a stalled endpoint, a device that refuses a request, a wrong bus bitrate,
// and devices that are not candleLights at all.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { ARTIFACTS, BASE_URL, collectErrors, goto, launchWithFakes } from './browser.mjs';

let browser;

before(async () => {
  browser = await launchWithFakes({ pageScript: 'fake-usb-page.js', workerScript: 'fake-usb-worker.js' });
});

after(async () => {
  await browser?.close();
});

/** The page, its errors, and every message of the fake device kept in window.__usb. */
async function open(profile = {}) {
  const page = await browser.context.newPage();
  await page.setViewportSize({ width: 1440, height: 900 });
  const errors = collectErrors(page);
  await goto(page, BASE_URL);
  await page.waitForSelector('body[data-ready="true"]');
  await page.evaluate(() => {
    window.__usb = [];
    new BroadcastChannel('bowden-fake-usb').addEventListener('message', (e) => window.__usb.push(e.data));
  });
  await setProfile(page, profile);
  await page.selectOption('#rig-param-adapter', 'gsusb');
  await page.selectOption('#rig-transport', 'serial');
  return { page, errors };
}

/**
 * Tells the fake what the device is, and waits until it knows. The fake
 * lives in the rig worker, whose module may still be loading when the page
 * is ready (a BroadcastChannel message sent before its listener exists is
 * lost), so the profile is sent again until the fake answers; setting it
 * twice is the same as once.
 */
async function setProfile(page, profile) {
  const k = await page.evaluate(() => window.__usb.length);
  const deadline = Date.now() + 30_000;
  for (;;) {
    await page.evaluate((p) => new BroadcastChannel('bowden-fake-usb').postMessage({ type: 'profile', profile: p }), profile);
    try {
      await page.waitForFunction((n) => window.__usb.slice(n).some((m) => m.type === 'profile-set'), k, { timeout: 500 });
      return;
    } catch (err) {
      if (Date.now() > deadline) throw new Error(`the fake candleLight never answered its profile (${err.message})`);
    }
  }
}

const stateIs = (page, state, timeout = 8000) =>
  page.waitForFunction((s) => document.getElementById('rig-panel').dataset.state === s, state, { timeout });

const messages = (page, type, from = 0) => page.evaluate(([t, n]) => window.__usb.slice(n).filter((m) => m.type === t), [type, from]);

/** Bulk OUT transfers: [{bytes, at}], each one gs_host_frame. */
const written = (page, from = 0) => messages(page, 'written', from);
// gs_host_frame: can_id at bytes 4..8, classic_can.data at 12..20.
const toMotor = (b) => b[4] === 0x41 && b[5] === 0x01;
const isMotorOff = (b) => toMotor(b) && b[12] === 0x80;
const isTorque = (b) => toMotor(b) && b[12] === 0xa1;

async function refusal(page) {
  try {
    await page.waitForFunction(() => /Refused/.test(document.getElementById('rig-status').textContent), null, { timeout: 8000 });
  } catch (err) {
    err.message += `; the status says: ${await page.textContent('#rig-status')}`;
    throw err;
  }
  return page.textContent('#rig-status');
}

/** Connect and Arm, as a user does; the page is then armed. */
async function connectAndArm(page) {
  await page.click('#rig-connect');
  await stateIs(page, 'connected');
  await page.click('#rig-arm');
  await stateIs(page, 'armed');
}

/** After a refused Connect the page is usable: closed, Connect enabled. */
async function assertUsable(page) {
  await stateIs(page, 'closed');
  assert.equal(await page.isDisabled('#rig-connect'), false, 'Connect is enabled again');
  assert.equal(await page.isDisabled('#rig-arm'), true);
}

test('a candleLight over WebUSB is configured by the kernel\'s requests and steps to 60 degrees', async () => {
  const { page, errors } = await open();
  // The chooser lists the ids of the kernel's gs_usb_table.
  await page.click('#rig-connect');
  await stateIs(page, 'connected');
  const filters = await page.evaluate(() => window.__usbFilters);
  assert.deepEqual(filters[0], { vendorId: 0x1d50, productId: 0x606f });
  assert.ok(filters.some((f) => f.vendorId === 0x1209 && f.productId === 0x2323), JSON.stringify(filters));
  // Claimed interface 0, then HOST_FORMAT, DEVICE_CONFIG, BT_CONST, BITTIMING, MODE start.
  assert.equal((await messages(page, 'claimed'))[0].interface, 0);
  const control = await messages(page, 'control');
  assert.deepEqual(control.map((c) => [c.direction, c.request, c.value, c.requestType, c.recipient]), [
    ['out', 0, 1, 'vendor', 'interface'],
    ['in', 5, 1, 'vendor', 'interface'],
    ['in', 4, 0, 'vendor', 'interface'],
    ['out', 1, 0, 'vendor', 'interface'],
    ['out', 2, 0, 'vendor', 'interface'],
  ]);
  assert.deepEqual(control[0].data, [0xef, 0xbe, 0, 0], 'gs_host_config.byte_order 0x0000beef');
  // gs_device_bittiming for 1 Mbit/s on 48 MHz: prop 6, phase1 7, phase2 2, sjw 1, brp 3.
  assert.deepEqual(control[3].data, [6, 0, 0, 0, 7, 0, 0, 0, 2, 0, 0, 0, 1, 0, 0, 0, 3, 0, 0, 0]);
  assert.deepEqual(control[4].data, [1, 0, 0, 0, 0, 0, 0, 0], 'gs_device_mode GS_CAN_MODE_START');
  assert.match(await page.getAttribute('#rig-panel', 'data-setup'), /^1000000 bit\/s, sample point 87\.5 %, brp 3/);
  await page.click('#rig-arm');
  await stateIs(page, 'armed');
  await page.click('#rig-run');
  await stateIs(page, 'running');
  await stateIs(page, 'idle', 10000);
  assert.match(await page.textContent('#rig-status'), /the experiment finished/i);
  const sse = Number(await page.getAttribute('#rig-metrics [data-metric="sse_deg"]', 'data-value'));
  assert.ok(Math.abs(sse) < 2, `steady-state error ${sse}°`);
  const out = await written(page);
  assert.ok(out.every((w) => w.bytes.length === 20 && w.endpoint === 2), 'one 20-byte gs_host_frame per bulk OUT, on endpoint 2');
  assert.ok(out.some((w) => isTorque(w.bytes)), 'torque commands went out');
  assert.ok(isMotorOff(out.findLast((w) => toMotor(w.bytes)).bytes), 'motor off last');
  // Disconnect resets the channel (GS_CAN_MODE_RESET) and closes the device.
  const k = (await messages(page, 'control')).length;
  await page.click('#rig-disconnect');
  await stateIs(page, 'closed');
  const reset = (await messages(page, 'control')).slice(k);
  assert.deepEqual(reset.map((c) => [c.request, c.data]), [[2, [0, 0, 0, 0, 0, 0, 0, 0]]]);
  assert.equal((await messages(page, 'closed')).length, 1);
  assert.deepEqual(errors, []);
  await page.close();
});

test('unplugging the candleLight mid-run takes the safety path: motor off tried, the recording kept', async () => {
  const { page, errors } = await open();
  await connectAndArm(page);
  await page.click('#rig-run');
  await stateIs(page, 'running');
  await page.waitForTimeout(500);
  const k = (await written(page)).length;
  await page.evaluate(() => new BroadcastChannel('bowden-fake-usb').postMessage({ type: 'unplug' }));
  await page.waitForFunction(() => /disconnected/.test(document.getElementById('rig-status').textContent), null, { timeout: 5000 });
  assert.match(await page.textContent('#rig-status'), /Motor off was sent.*recording \(\d+ samples\) is kept/);
  assert.equal(await page.getAttribute('#rig-panel', 'data-stop-kind'), 'disconnect');
  const after = await written(page, k);
  assert.ok(after.some((w) => isMotorOff(w.bytes)), 'motor off was tried after the unplug');
  assert.ok(Number(await page.getAttribute('#rig-panel', 'data-samples')) > 50);
  assert.deepEqual(errors, []);
  await page.close();
});

for (const direction of ['in', 'out']) {
  test(`a stalled bulk ${direction.toUpperCase()} endpoint is cleared and stops the run with motor off`, async () => {
    const { page, errors } = await open();
    await connectAndArm(page);
    await page.click('#rig-run');
    await stateIs(page, 'running');
    await page.waitForTimeout(300);
    const k = (await written(page)).length;
    await page.evaluate((d) => new BroadcastChannel('bowden-fake-usb').postMessage({ type: 'stall', direction: d }), direction);
    await stateIs(page, 'idle', 5000);
    const ep = direction === 'in' ? 1 : 2;
    assert.match(await page.textContent('#rig-status'), new RegExp(`Stopped: the USB link to the adapter failed: endpoint ${ep} ${direction.toUpperCase()} stalled \\(the halt was cleared\\)\\. Motor off was sent`));
    assert.equal(await page.getAttribute('#rig-panel', 'data-stop-kind'), 'fault');
    assert.deepEqual((await messages(page, 'cleared')).map((c) => [c.direction, c.endpoint]).slice(0, 1), [[direction, ep]]);
    const after = (await written(page, k)).map((w) => w.bytes);
    const off = after.findIndex(isMotorOff);
    assert.ok(off >= 0, 'motor off after the stall');
    assert.ok(!after.slice(off).some(isTorque), 'no torque after motor off');
    // Usable: arming again works.
    await page.click('#rig-arm');
    await stateIs(page, 'armed');
    assert.deepEqual(errors, []);
    await page.close();
  });
}

test('a device that refuses a gs_usb request is refused in words, and the page stays usable', async () => {
  // GS_USB_BREQ_BITTIMING stalls.
  const { page, errors } = await open({ refuse: 1 });
  await page.click('#rig-connect');
  assert.match(await refusal(page), /Refused \(open\): the adapter refused the gs_usb request BITTIMING \(stall\)/);
  await assertUsable(page);
  assert.deepEqual(await written(page), [], 'nothing went to the bus');
  assert.equal((await messages(page, 'closed')).length, 1, 'the device was let go');
  // The same page connects once the device behaves.
  await setProfile(page, {});
  await connectAndArm(page);
  assert.deepEqual(errors, []);
  await page.close();
});

test('at a wrong bus bitrate nothing is acknowledged: the error frames stop arming with motor off', async () => {
  const { page, errors } = await open({ busBps: 500_000 });
  await page.click('#rig-connect');
  await stateIs(page, 'connected');
  await page.click('#rig-arm');
  await stateIs(page, 'idle', 5000);
  const text = await page.textContent('#rig-status');
  assert.match(text, /Stopped: the adapter reported a CAN bus error: no acknowledgement.*check .*the bitrate.*Motor off was sent/);
  assert.equal(await page.getAttribute('#rig-panel', 'data-stop-kind'), 'fault');
  assert.ok((await written(page)).some((w) => isMotorOff(w.bytes)));
  assert.deepEqual(errors, []);
  await page.close();
});

test('a clock that cannot make 1 Mbit/s is refused before the channel starts', async () => {
  const { page } = await open({ fclkHz: 1_000_000 });
  await page.click('#rig-connect');
  assert.match(await refusal(page), /1\.000 MHz CAN clock cannot make 1 Mbit\/s/);
  await assertUsable(page);
  const control = await messages(page, 'control');
  assert.ok(!control.some((c) => c.request === 2), 'no MODE start');
  await page.close();
});

for (const [kind, expected] of [
  ['cdc', /not a gs_usb \(candleLight\) adapter: it has no vendor-class interface \(interface classes \[02, 0A\]\)/],
  ['one-endpoint', /interface 0 of this device has 1 bulk endpoint where gs_usb needs one IN and one OUT/],
  ['claimed', /would not let this page claim the adapter \(Unable to claim interface\.\)\. On Linux the kernel's gs_usb driver holds it: unbind it/],
]) {
  test(`a device that is ${kind === 'cdc' ? 'not gs_usb' : kind === 'one-endpoint' ? 'short of endpoints' : 'held by the kernel'} gets a clear refusal and the page stays usable`, async () => {
    const { page, errors } = await open({ kind });
    await page.click('#rig-connect');
    assert.match(await refusal(page), expected);
    assert.equal(await page.evaluate(() => document.getElementById('rig-status').classList.contains('alarm')), true);
    await assertUsable(page);
    assert.deepEqual(await messages(page, 'control'), [], 'no request went to a device that is not one');
    assert.deepEqual(errors, []);
    await page.close();
  });
}

test('the Connect menu offers candleLight (WebUSB), with its setup help from the adapter list', async () => {
  const { page, errors } = await open();
  const options = await page.$$eval('#rig-param-adapter option', (os) => os.map((o) => [o.value, o.textContent]));
  assert.ok(options.some(([v, t]) => v === 'gsusb' && t === 'candleLight (WebUSB)'), JSON.stringify(options));
  assert.equal(await page.getAttribute('#rig-protocol', 'data-protocol'), 'gsusb');
  assert.equal(await page.getAttribute('#rig-adapter-help', 'data-adapter'), 'gsusb');
  const help = await page.textContent('#rig-adapter-help');
  assert.match(help, /No real candleLight adapter has been tried/);
  assert.match(help, /Linux: the kernel's gs_usb driver claims the adapter/);
  assert.match(help, /Windows: the firmware's WCID descriptors make Windows bind WinUSB/);
  assert.match(help, /macOS: there is no driver/);
  assert.ok((await page.$$('#rig-adapter-help code')).length >= 2, 'the commands are code');
  await page.locator('#rig-panel').screenshot({ path: join(ARTIFACTS, 'rig-candlelight.png') });
  // Another adapter, other help.
  await page.selectOption('#rig-param-adapter', 'slcan');
  assert.match(await page.textContent('#rig-adapter-help'), /dialout/);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the virtual rig behind gs_usb runs the same set-up and steps to 60 degrees', async () => {
  const { page, errors } = await open();
  await page.selectOption('#rig-transport', 'virtual');
  await page.click('#rig-connect');
  await stateIs(page, 'connected');
  assert.match(await page.getAttribute('#rig-panel', 'data-setup'), /^1000000 bit\/s/);
  await page.click('#rig-arm');
  await stateIs(page, 'armed');
  await page.click('#rig-run');
  await stateIs(page, 'idle', 10000);
  assert.match(await page.textContent('#rig-status'), /the experiment finished/i);
  assert.deepEqual(errors, []);
  await page.close();
});

/** A gs_host_frame's echo_id (bytes 0..4, little-endian). */
const echoId = (b) => (b[0] | (b[1] << 8) | (b[2] << 16) | (b[3] << 24)) >>> 0;

test('Disconnect mid-run: the adapter echoes motor off before the channel is reset', async () => {
  const { page, errors } = await open();
  await connectAndArm(page);
  await page.click('#rig-run');
  await stateIs(page, 'running');
  await page.waitForTimeout(400);
  const k = await page.evaluate(() => window.__usb.length);
  await page.click('#rig-disconnect');
  await stateIs(page, 'closed');
  await page.waitForFunction((n) => window.__usb.slice(n).some((m) => m.type === 'closed'), k);
  const log = await page.evaluate((n) => window.__usb.slice(n), k);
  const lastOff = log.findLastIndex((m) => m.type === 'written' && isMotorOff(m.bytes));
  assert.ok(lastOff >= 0, 'motor off was written');
  const offId = echoId(log[lastOff].bytes);
  // MODE (2) with GS_CAN_MODE_RESET (0): the channel's reset.
  const reset = log.findIndex((m) => m.type === 'control' && m.request === 2 && m.data?.[0] === 0);
  assert.ok(reset > lastOff, 'the reset comes after motor off');
  const echoed = log.slice(lastOff, reset).some((m) => {
    if (m.type !== 'read') return false;
    for (let i = 0; i + 20 <= m.bytes.length; i += 20) if (echoId(m.bytes.slice(i, i + 20)) === offId) return true;
    return false;
  });
  assert.ok(echoed, `the echo of motor off (echo id ${offId}) was read before the reset`);
  assert.ok(!log.slice(lastOff).some((m) => m.type === 'written' && isTorque(m.bytes)), 'no torque after motor off');
  assert.deepEqual(errors, []);
  await page.close();
});

test('a candleLight whose gs_usb interface is number 1 is claimed and set up there', async () => {
  const { page, errors } = await open({ kind: 'candle-at-1' });
  await connectAndArm(page);
  assert.deepEqual((await messages(page, 'claimed')).map((m) => m.interface), [1]);
  const controls = await messages(page, 'control');
  // HOST_FORMAT (0) and DEVICE_CONFIG (5) carry the interface in wIndex.
  for (const request of [0, 5]) {
    const sent = controls.filter((c) => c.request === request);
    assert.ok(sent.length > 0, `request ${request} was sent`);
    assert.ok(sent.every((c) => c.index === 1 && c.value === 1), JSON.stringify(sent));
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test('of two adapters granted to the page, the one chosen is opened', async () => {
  const { page, errors } = await open();
  await page.evaluate(() => {
    window.__usbChosen = 'CANDLE-0000';
  });
  await connectAndArm(page);
  assert.deepEqual((await messages(page, 'opened')).map((m) => m.serialNumber), ['CANDLE-0000']);
  assert.deepEqual(errors, []);
  await page.close();
});
