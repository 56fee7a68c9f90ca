// The units passport: for a dropped EuRoC-style log with gyro and accelerometer columns the
// page's passport tables hold the numbers `gyroarray export --to passport --json` prints for
// the same file, each download is byte-identical to the CLI's file (with and without a filter
// rate and a conservative level), a second axis or the array's output chosen gives its own
// files (its name in theirs, its accelerometer), a datasheet typed in gives the CLI's datasheet passport and
// its Allan curve over the log's, and a unit the field does not take gives a message naming
// the field and the units, with the log's passport kept.
import { before, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { ROOT, pageForFile, shots } from './harness.mjs';

// The CLI the page is compared with, built before the page's hooks start their timers.
execFileSync('cargo', ['build', '-q', '-p', 'gyroarray-cli'], { cwd: ROOT });
let page, dir;
pageForFile({ chart: '#fig9', ready: (s) => ({ page } = s) });
before(() => { dir = mkdtempSync(join(tmpdir(), 'gyroarray-passport-')); });

const LOG = 'imu0.csv';
const TOOLS = ['kalibr', 'vins', 'matlab', 'gnss-ins-sim', 'ros-cov'];

// A EuRoC imu0/data.csv of a static IMU: 100 Hz for 30 min, each gyro axis white noise
// (0.005 rad/s per sample) plus a random-walk bias, each accelerometer axis white noise
// (0.02 m/s² per sample) plus a random walk, around gravity on z.
function writeLog() {
  let seed = 12345;
  const gauss = () => {
    let s = 0;
    for (let i = 0; i < 12; i++) { seed = (seed * 48271) % 2147483647; s += seed / 2147483647; }
    return s - 6;
  };
  const lines = ['#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]'];
  const bias = [0, 0, 0, 0, 0, 0];
  const t0 = 1403636579758555392n;
  for (let k = 0; k < 180000; k++) {
    const row = [String(t0 + BigInt(k) * 10000000n)];
    for (let c = 0; c < 6; c++) {
      bias[c] += (c < 3 ? 2e-5 : 1e-4) * gauss();
      const v = bias[c] + (c < 3 ? 0.005 : 0.02) * gauss() + (c === 5 ? 9.81 : 0);
      row.push(v.toPrecision(9));
    }
    lines.push(row.join(','));
  }
  writeFileSync(join(dir, LOG), lines.join('\n') + '\n');
}

/** `gyroarray export ARGS` run in the log's directory (so the file is named as the page names it). */
const cli = (...args) => execFileSync(join(ROOT, 'target', 'debug', 'gyroarray'), ['export', ...args],
  { cwd: dir, maxBuffer: 1 << 28, stdio: ['ignore', 'pipe', 'ignore'] }).toString();

/** Asserts the page's file `page` is the CLI's `cli` in the page's words for what to do: each
 * line the same up to a parenthesis where the CLI names a flag, that line with no flag. */
function sameFile(page, cli, what) {
  const [p, c] = [page.split('\n'), cli.split('\n')];
  assert.equal(p.length, c.length, what);
  c.forEach((line, i) => {
    const at = line.search(/\([^()]*--[a-z]/);
    assert.equal(at < 0 ? p[i] : p[i].slice(0, at + 1), at < 0 ? line : line.slice(0, at + 1), `${what}, line ${i + 1}`);
    assert.doesNotMatch(p[i], /--[a-z]/, `${what}, line ${i + 1}`);
  });
}

async function downloaded(selector) {
  const [d] = await Promise.all([page.waitForEvent('download', { timeout: 10000 }).catch((e) => { throw new Error(`${selector}: ${e.message}`); }), page.click(selector)]);
  return { name: d.suggestedFilename(), text: readFileSync(await d.path(), 'utf8') };
}

/** RFC 4180 fields of each line of `text`. */
function parseCsv(text) {
  const rows = [];
  let row = [], field = '', quoted = false;
  for (let i = 0; i < text.length; i++) {
    const c = text[i];
    if (quoted) {
      if (c === '"' && text[i + 1] === '"') { field += '"'; i++; } else if (c === '"') quoted = false; else field += c;
    } else if (c === '"') quoted = true;
    else if (c === ',') { row.push(field); field = ''; } else if (c === '\n') { row.push(field); rows.push(row); row = []; field = ''; } else field += c;
  }
  return rows;
}

/** The passport options typed in the page, then the passport recomputed. */
async function setOptions(rate, level) {
  await page.fill('#passport-rate', rate);
  await page.fill('#passport-conservative', level);
  await page.dispatchEvent('#passport-conservative', 'change');
}

const shown = () => page.getAttribute('#passport-status', 'data-shown');

test('a dropped EuRoC log: the passport table holds the CLI\'s passport numbers, gyro and accelerometer', async () => {
  writeLog();
  await page.evaluate(() => { document.querySelector('#data-status').textContent = ''; });
  await page.setInputFiles('#data-file', join(dir, LOG));
  await page.waitForFunction(() => /Read \d+ channel|kept\)/.test(document.querySelector('#data-status').textContent), null, { timeout: 120000 });
  assert.match(await page.textContent('#data-status'), /Read 3 channels × 180,000 samples/);
  await page.waitForFunction(() => /imu0\.csv/.test(document.querySelector('#passport-status').textContent));
  const p = JSON.parse(cli(LOG, '--to', 'passport', '--json'));
  assert.equal(p.origin, 'identified from imu0.csv (Allan fit, with standard errors)');
  assert.deepEqual(p.sensors.map((s) => [s.sensor, s.channel]), [['gyro', 'w_RS_S_x'], ['accelerometer', 'a_RS_S_x']]);
  // Every term of both sensors, cell by cell (data-value is the unrounded number).
  const rows = await page.$$eval('table[data-result="passport"] tbody tr', (trs) => trs.map((tr) => [tr.children[0].textContent,
    ...[...tr.children].slice(1).map((c) => (c.dataset.value === undefined ? c.textContent : Number(c.dataset.value)))]));
  const want = p.sensors.flatMap((s) => s.terms.map((e) => [`${s.sensor === 'gyro' ? 'gyro' : 'accelerometer'} ${s.channel}: ${e.symbol} ${e.name}`,
    e.ieee.value, e.ieee.unit, e.si.value, e.si.unit, e.per_sample_log?.value ?? '—', e.per_sample_rate?.value ?? '—',
    (e.per_sample_log ?? e.per_sample_rate)?.unit ?? '—', e.per_sample_formula]));
  assert.deepEqual(rows, want);
  assert.ok(want.length >= 4, `${want.length} terms: N and K of both sensors at least`);
  // The standard errors, through the table's CSV (unrounded, one field per header).
  const csv = parseCsv((await downloaded('[data-export-table="passport"]')).text);
  for (const r of csv) assert.equal(r.length, csv[0].length);
  const col = csv[0].indexOf('IEEE 952 std. error');
  assert.ok(col > 0, csv[0].join());
  assert.deepEqual(csv.slice(1).map((r) => Number(r[col])), p.sensors.flatMap((s) => s.terms.map((e) => e.ieee.std_err)));
  // Each tool's fields.
  const fields = await page.$$eval('table[data-result="passport-tools"] tbody tr', (trs) => trs.map((tr) => [tr.children[0].textContent,
    tr.children[2].dataset.value === undefined ? null : Number(tr.children[2].dataset.value), tr.children[3].textContent]));
  assert.deepEqual(fields, p.tools.flatMap((t) => t.fields.map((f) => [f.name, f.value?.value ?? null, f.value?.unit ?? '—'])));
  assert.ok(fields.some(([n, v]) => n === 'accelerometer_noise_density' && v > 0), 'the Kalibr file gets accelerometer terms');
});

test('each download is the file `gyroarray export` writes, in the page’s words, and says what it is', async () => {
  const labels = await page.$$eval('#passport-downloads li', (lis) => lis.map((li) => [li.querySelector('button').dataset.download, li.querySelector('button').textContent, li.querySelector('.hint').textContent]));
  assert.deepEqual(labels.map((l) => l[0]), [...TOOLS, 'passport']);
  for (const [, label, about] of labels) {
    assert.match(label, /\(.+\.(yaml|m|py|json)\)$/, label);
    assert.match(about, /^[A-Z].+\.$/, about);
  }
  for (const [rate, level] of [['', ''], ['400', '0.95']]) {
    await setOptions(rate, level);
    const extra = [...(rate ? ['--rate', rate] : []), ...(level ? ['--conservative', level] : [])];
    for (const tool of TOOLS) {
      const d = await downloaded(`[data-download="${tool}"]`);
      sameFile(d.text, cli(LOG, '--to', tool, ...extra), `${tool} ${extra.join(' ')}`);
    }
    const j = await downloaded('[data-download="passport"]');
    assert.equal(j.name, 'passport-w_RS_S_x.json');
    sameFile(j.text, cli(LOG, '--to', 'passport', '--json', ...extra), `passport ${extra.join(' ')}`);
  }
  const kalibr = (await downloaded('[data-download="kalibr"]')).text;
  assert.match(kalibr, /one-sided 95 % upper confidence bound/);
  assert.match(kalibr, /^update_rate: 4\.000000e\+02/m);
  await setOptions('', '');
});

/** The gyro output `label` chosen in the passport's form. */
async function chooseGyro(label) {
  await page.selectOption('#passport-output', { label });
  await page.dispatchEvent('#passport-output', 'change');
}

/** The number a file writes for `key`. */
const written = (text, key) => Number(text.match(new RegExp(`^${key}: (\\S+)`, 'm'))[1]);

test('a second axis chosen: its own files, named by it, its accelerometer, the CLI\'s --gyro files', async () => {
  const options = await page.$$eval('#passport-output option', (os) => os.map((o) => o.textContent));
  assert.deepEqual(options.slice(0, 3), ['w_RS_S_x', 'w_RS_S_y', 'w_RS_S_z']);
  assert.ok(options.some((o) => /^the array: Kalman virtual gyro/.test(o)), options.join(' | '));
  const first = await downloaded('[data-download="kalibr"]');
  await chooseGyro('w_RS_S_y');
  const second = await downloaded('[data-download="kalibr"]');
  assert.equal(first.name, 'imu-w_RS_S_x.yaml');
  assert.equal(second.name, 'imu-w_RS_S_y.yaml');
  sameFile(second.text, cli(LOG, '--to', 'kalibr', '--gyro', 'w_RS_S_y'), 'kalibr --gyro w_RS_S_y');
  // The second axis's values, not the first's: what the page's table shows for w_RS_S_y.
  const n = written(second.text, 'gyroscope_noise_density');
  assert.notEqual(n, written(first.text, 'gyroscope_noise_density'));
  const rows = await page.$$eval('table[data-result="passport"] tbody tr', (trs) => trs.map((tr) => [tr.children[0].textContent, Number(tr.children[3].dataset.value)]));
  const shownN = rows.find(([what]) => /^gyro w_RS_S_y: N /.test(what));
  assert.ok(shownN, rows.map((r) => r[0]).join(' | '));
  assert.ok(Math.abs(n / shownN[1] - 1) < 1e-6, `${n} against the table's ${shownN[1]}`);
  // The accelerometer on its axis.
  assert.match(second.text, /^# accelerometer: a_RS_S_y$/m);
  assert.ok(rows.some(([what]) => /^accelerometer a_RS_S_y: /.test(what)), rows.map((r) => r[0]).join(' | '));
  assert.notEqual(written(second.text, 'accelerometer_noise_density'), written(first.text, 'accelerometer_noise_density'));
  // The array's output: every key Kalibr refuses a file without, each a number, the CLI's file.
  const kalman = options.find((o) => /^the array: Kalman virtual gyro/.test(o));
  await chooseGyro(kalman);
  const virt = await downloaded('[data-download="kalibr"]');
  assert.equal(virt.name, 'imu-kalman.yaml');
  for (const key of ['update_rate', 'accelerometer_noise_density', 'accelerometer_random_walk', 'gyroscope_noise_density', 'gyroscope_random_walk']) {
    assert.match(virt.text, new RegExp(`^${key}: \\d\\.\\d+e[-+]\\d\\d `, 'm'), key);
  }
  sameFile(virt.text, cli(LOG, '--to', 'kalibr', '--gyro', 'kalman'), 'kalibr --gyro kalman');
  await chooseGyro('w_RS_S_x');
  assert.equal((await downloaded('[data-download="kalibr"]')).text, first.text);
});

const DATASHEET = {
  name: 'ADIS16448', rate_hz: 200,
  gyro: { angle_random_walk: '0.66 °/√h', in_run_bias_stability: '14.5 °/h', rate_random_walk: '10 deg/h/sqrt(h)', bias_instability_tau_s: 100 },
  accel: { noise_density: '230 µg/√Hz', bias_instability: '0.2 mg', acceleration_random_walk: '1e-4 m/s²/√s' },
};

async function typeDatasheet(d) {
  await page.click('#datasheet summary');
  await page.fill('#ds-name', d.name);
  await page.fill('#ds-rate', String(d.rate_hz));
  for (const sensor of ['gyro', 'accel']) {
    for (const [key, v] of Object.entries(d[sensor])) await page.fill(`[data-ds="${sensor}.${key}"]`, String(v));
  }
  await page.click('#datasheet-use');
}

test('a datasheet typed in: the CLI\'s datasheet files, and its curve over the log\'s', async () => {
  await setOptions('', '');
  await typeDatasheet(DATASHEET);
  assert.equal(await shown(), 'datasheet');
  const file = join(dir, 'adis16448.json');
  writeFileSync(file, JSON.stringify(DATASHEET));
  for (const tool of TOOLS) {
    assert.equal((await downloaded(`[data-download="${tool}"]`)).text, cli('--datasheet', file, '--to', tool), tool);
  }
  assert.equal((await downloaded('[data-download="passport"]')).text, cli('--datasheet', file, '--to', 'passport', '--json'));
  // Both charts: the log's curve and the datasheet's, labelled as such.
  for (const id of ['passport-gyro', 'passport-accel']) {
    assert.equal(await page.getAttribute(`#${id}`, 'data-drawn'), 'true', id);
    const rows = parseCsv((await downloaded(`[data-export-chart="${id}"]:nth-child(3)`)).text);
    const labels = new Set(rows.slice(1).map((r) => r[0]));
    assert.ok(labels.has('datasheet (ADIS16448)') && [...labels].some((l) => / \(log\)$/.test(l)), [...labels].join());
  }
  // The datasheet's gyro curve is √(N²/τ + (0.664·B)² + K²τ/3) with N, B and K as typed, in °/h.
  const rows = parseCsv((await downloaded('[data-export-chart="passport-gyro"]:nth-child(3)')).text);
  const sheet = rows.filter((r) => r[0] === 'datasheet (ADIS16448)');
  assert.ok(sheet.length > 5, `${sheet.length} points`);
  const n = 0.66 * 60, floor = 14.5, k = 10 / 60;
  for (const [, t, adev] of sheet) {
    const expected = Math.sqrt(n * n / Number(t) + floor * floor + k * k * Number(t) / 3);
    assert.ok(Math.abs(Number(adev) / expected - 1) < 1e-9, `τ ${t}: ${adev} vs ${expected}`);
  }
  await shots(page, '#passport', 'passport');
});

test('a unit the field does not take: a message naming the field and its units, and the log\'s passport kept', async () => {
  await page.selectOption('#passport-show', 'record');
  await page.dispatchEvent('#passport-show', 'change');
  const before = await page.textContent('table[data-result="passport"]');
  assert.match(before, /w_RS_S_x/);
  await page.fill('[data-ds="gyro.angle_random_walk"]', '0.66 °/h');
  await page.click('#datasheet-use');
  const message = await page.textContent('[data-err="gyro.angle_random_walk"]');
  assert.match(message, /gyro\.angle_random_walk: unit '°\/h' is not allowed; give one of °\/√h, °\/√s/);
  assert.equal(await page.getAttribute('[data-ds="gyro.angle_random_walk"]', 'aria-invalid'), 'true');
  assert.equal(await shown(), 'record');
  assert.equal(await page.inputValue('#passport-show'), 'record', 'the choice says what is shown');
  assert.equal(await page.textContent('table[data-result="passport"]'), before);
  assert.equal(await page.getAttribute('#passport-gyro', 'data-drawn'), 'true');
  assert.match(await page.textContent('#passport-status'), /imu0\.csv.*Not used: datasheet: gyro\.angle_random_walk/);
  assert.match(await page.textContent('#data-status'), /Read 3 channel/);
  await shots(page, '#passport', 'passport-bad-unit');
  // Fixed, it is used again.
  await page.fill('[data-ds="gyro.angle_random_walk"]', '0.66 deg/rt-hr');
  await page.click('#datasheet-use');
  assert.equal(await page.textContent('[data-err="gyro.angle_random_walk"]'), '');
  assert.equal(await shown(), 'datasheet');
});
