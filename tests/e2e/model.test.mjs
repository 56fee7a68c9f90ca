// The identified model on the page: each analysed channel's fitted model drawn over its Allan
// curve with the residuals, the model's numbers equal to `gyroarray analyse --json`'s, the
// caption stating the fit's verdict as the CLI's notes do, the τ inputs of section 2 changing
// the fit as --tau-min does (and a bad one named beside its field), and what the log
// resolves in the planner's words.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { ROOT, inkedPixels, pageForFile, shots } from './harness.mjs';

const shared = {};
pageForFile({ chart: '#fig9', ready: (s) => Object.assign(shared, s) });
const dir = mkdtempSync(join(tmpdir(), 'gyroarray-model-'));

// Two channels at 10 Hz for 2000 s: white noise (sd 0.05 °/s) with a sinusoid of period 20 s
// on it, whose Allan bump no power-law model follows.
function bumpyCsv() {
  let state = 12345n;
  const mask = (1n << 64n) - 1n;
  const uniform = () => {
    state = (state * 6364136223846793005n + 1442695040888963407n) & mask;
    return (Number(state >> 11n) + 0.5) / 2 ** 53;
  };
  const gauss = () => Math.sqrt(-2 * Math.log(uniform())) * Math.cos(2 * Math.PI * uniform());
  const rows = ['time_s,gyro_1,gyro_2'];
  for (let i = 0; i < 20000; i++) {
    const t = i / 10;
    const bump = 0.05 * Math.sin(2 * Math.PI * t / 20);
    rows.push(`${t},${0.05 * gauss() + bump},${0.05 * gauss() + bump}`);
  }
  const path = join(dir, 'bumpy.csv');
  writeFileSync(path, rows.join('\n') + '\n');
  return path;
}

const cli = (args) => JSON.parse(execFileSync('cargo', ['run', '-q', '-p', 'gyroarray-cli', '--', ...args], { cwd: ROOT, maxBuffer: 1 << 28 }));

async function analyseFile(page, path) {
  await page.evaluate(() => { document.querySelector('#data-status').textContent = ''; });
  if (path) await page.setInputFiles('#data-file', path); else await page.click('#data-analyse');
  await page.waitForFunction(() => /Read \d+ channel|\(the results shown before are kept\)/.test(document.querySelector('#data-status').textContent), null, { timeout: 60000 });
  return page.textContent('#data-status');
}

// The numbers of table model-i by column, from the cells' data-value.
const columns = (page, i) => page.$$eval(`table[data-result="model-${i}"] tbody tr`, (trs) => {
  const cols = [];
  for (const tr of trs) [...tr.children].forEach((c, j) => { (cols[j] ??= []).push(c.dataset.value === undefined ? null : Number(c.dataset.value)); });
  return cols;
});

async function assertModelsAre(page, json) {
  for (const [i, name] of ['gyro_1', 'gyro_2'].entries()) {
    const m = json.channels[name].summary.noise.model;
    const [tau, , adev, lo, hi, res] = await columns(page, i);
    assert.deepEqual(tau, m.tau_s, `${name} τ`);
    assert.deepEqual(adev, m.adev.map((v) => v * 3600), `${name} model`);
    assert.deepEqual(lo, m.lo.map((v) => v * 3600), `${name} band low`);
    assert.deepEqual(hi, m.hi.map((v) => v * 3600), `${name} band high`);
    assert.deepEqual(res, m.residual_sigma, `${name} residuals`);
  }
}

test('a simulated run draws each gyro\'s fitted model', async () => {
  const { page } = shared;
  const figures = await page.$$('#model-fits figure');
  const gyros = await page.$eval('#f-gyros', (e) => Number(e.value));
  assert.equal(figures.length, gyros);
  assert.ok(await inkedPixels(page, '#model-fit-0') > 5000, 'the fit is drawn');
  assert.ok(await inkedPixels(page, '#model-res-0') > 2000, 'the residuals are drawn');
  assert.match(await page.textContent('#model-fits figcaption'), /^gyro_1: fit over τ = .* the five-term model (fits|does not fit)/);
});

test('a log\'s models are the CLI\'s, the caption says its verdict, and the τ inputs refit it', async () => {
  const { page } = shared;
  const log = bumpyCsv();
  assert.match(await analyseFile(page, log), /Read 2 channels × 20,000 samples/);
  const whole = cli(['analyse', log, '--json']);
  await assertModelsAre(page, whole);
  const captions = await page.$$eval('#model-fits figcaption', (cs) => cs.map((c) => c.textContent));
  assert.equal(captions.length, 2);
  for (const [i, name] of ['gyro_1', 'gyro_2'].entries()) {
    const note = whole.notes.find((n) => n.startsWith(`${name}: fit over τ`));
    assert.ok(note, `the CLI notes the verdict of ${name}: ${whole.notes.join(' | ')}`);
    // The same words but for what to do: the CLI's flags, the page's fields.
    const said = note.replace(/--tau-(min|max).*$/, '');
    assert.ok(captions[i].startsWith(said), `${captions[i]}\nvs\n${note}`);
    assert.doesNotMatch(captions[i], /--[a-z]/);
    assert.match(captions[i], /does not fit \(χ²\/dof = [\d.]+, 99 % limit [\d.]+, \d+ dof\)/);
  }
  assert.match(await page.textContent('#analysis-notes'), /gyro_1: fit over τ = .*does not fit/);
  // What the log resolves, in the planner's words.
  const resolves = await page.$$eval('#data-resolution li', (ls) => ls.map((l) => l.textContent));
  assert.equal(resolves.length, 3, resolves.join(' | '));
  assert.match(resolves[0], /^ARW: resolved, .* to ±[\d.]+ %; a log of ≈ .* would give ±10 %/);
  assert.match(resolves.join('\n'), /RRW: (resolved|not resolved)/);
  await shots(page, '#model-fits figure[data-chart="model-fit-0"]', 'model-fit');
  await shots(page, '#data-resolution', 'model-resolution');

  // The τ inputs: the fit over τ ≥ 0.4 s and ≤ 5 s is the CLI's over the same range.
  await page.fill('#data-tau-min', '0.4');
  await page.fill('#data-tau-max', '5');
  assert.match(await analyseFile(page, null), /Read 2 channel/);
  const ranged = cli(['analyse', log, '--json', '--tau-min', '0.4', '--tau-max', '5']);
  await assertModelsAre(page, ranged);
  const [tau] = await columns(page, 0);
  assert.ok(tau[0] >= 0.4 && tau.at(-1) <= 5, tau.join(' '));
  await shots(page, '#model-fits figure[data-chart="model-fit-0"]', 'model-fit-ranged');

  // A bad value is refused beside its field, and what was shown is kept.
  await page.fill('#data-tau-max', '');
  await page.fill('#data-tau-min', '-1');
  const status = await analyseFile(page, null);
  assert.match(status, /tau_min: -1 s; give a positive number of seconds/);
  assert.match(await page.textContent('[data-err="tau_min"]'), /^tau_min: -1 s/);
  await page.fill('#data-tau-min', '');
  await page.screenshot({ path: join(ROOT, 'tests/e2e/artifacts/model-bad-tau.png') });
});
