// The page loads cleanly, simulates, draws, validates, and its CSV is
// byte-identical to the native CLI's for the same config and seed.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { mkdtempSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { ROOT, drawn, inkedPixels, launch, openPage, screenshot, serve } from './harness.mjs';

let server, browser;
before(async () => { server = await serve(); browser = await launch(); });
after(async () => { await browser?.close(); server?.stop(); });

test('page loads without console errors and the first simulation draws Figure 5(a)', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await drawn(page, '#fig5a', { timeout: 20000 });
  assert.match(await page.textContent('#sim-status'), /Simulated 8 gyros × 36,000 samples/);
  const inked = await inkedPixels(page, '#fig5a');
  assert.ok(inked > 5000, `only ${inked} non-white pixels on the canvas`);
  await screenshot(page, 'simulation-default');
  assert.deepEqual(problems, []);
  await page.close();
});

test('an invalid ρ shows the bound beside its field, keeps the text and the chart', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await drawn(page, '#fig5a', { timeout: 20000 });
  const before = await inkedPixels(page, '#fig5a');
  await page.fill('#f-rrw-rho', '-0.143');
  await page.click('#simulate');
  const msg = await page.textContent('[data-err="rrw_correlation"]');
  assert.match(msg, /-0\.142857 < ρ < 1/);
  assert.equal(await page.inputValue('#f-rrw-rho'), '-0.143');
  assert.equal(await page.getAttribute('#f-rrw-rho', 'aria-invalid'), 'true');
  assert.equal(await inkedPixels(page, '#fig5a'), before);
  await page.fill('#f-arw', '0.1, x');
  await page.fill('#f-rrw-rho', '0');
  await page.click('#simulate');
  assert.match(await page.textContent('[data-err="arw_deg_rt_h"]'), /arw_deg_rt_h/);
  assert.equal(await page.inputValue('#f-arw'), '0.1, x');
  await screenshot(page.locator('#sim-form'), 'simulation-invalid');
  assert.deepEqual(problems, []);
  await page.close();
});

test('same seed gives a byte-identical CSV in the page and natively', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await drawn(page, '#fig5a', { timeout: 20000 });
  await page.fill('#f-gyros', '3');
  await page.fill('#f-duration', '120');
  await page.fill('#f-seed', '20261212');
  await page.fill('#f-rrw-rho', '[[1, 0.3, -0.2], [0.3, 1, 0.1], [-0.2, 0.1, 1]]');
  // Every term: flicker, Gauss–Markov, ramp, angle and rate quantization.
  await page.fill('#f-bi', '5');
  await page.fill('#f-gm', '3, 0, 8');
  await page.fill('#f-gmtc', '20');
  await page.fill('#f-ramp', '1e4, -2e4, 0');
  await page.fill('#f-aq', '2e-4');
  await page.fill('#f-q', '1e-4');
  await page.selectOption('#f-input', 'sine');
  await page.click('#simulate');
  await page.waitForFunction(() => /Simulated 3 gyros/.test(document.querySelector('#sim-status').textContent));
  const [configDownload] = await Promise.all([page.waitForEvent('download'), page.click('#export-config')]);
  const dir = mkdtempSync(join(tmpdir(), 'gyroarray-e2e-'));
  const configPath = join(dir, 'config.json');
  await configDownload.saveAs(configPath);
  await page.click('#export-csv');
  await page.waitForFunction(() => /^[0-9a-f]{64}$/.test(document.querySelector('#csv-sha256').textContent));
  const pageHash = await page.textContent('#csv-sha256');
  const csv = execFileSync('cargo', ['run', '-q', '-p', 'gyroarray-cli', '--', 'simulate', '--config', configPath],
    { cwd: ROOT, maxBuffer: 1 << 28 });
  const nativeHash = createHash('sha256').update(csv).digest('hex');
  assert.equal(csv.toString().split('\n')[0], 'time_s,gyro_1,gyro_2,gyro_3,true_rate');
  assert.equal(pageHash, nativeHash);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a shared URL reopens the same run (same CSV bytes)', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await drawn(page, '#fig5a', { timeout: 20000 });
  await page.fill('#f-gyros', '4');
  await page.fill('#f-duration', '30');
  await page.fill('#f-seed', '99');
  await page.selectOption('#f-input', 'step');
  await page.fill('#f-in-at', '12.5');
  await page.click('#simulate');
  await page.waitForFunction(() => /Simulated 4 gyros/.test(document.querySelector('#sim-status').textContent));
  const hashOf = async (p) => {
    await p.click('#export-csv');
    await p.waitForFunction(() => /^[0-9a-f]{64}$/.test(document.querySelector('#csv-sha256').textContent));
    return p.textContent('#csv-sha256');
  };
  const first = await hashOf(page);
  const shared = page.url();
  assert.match(shared, /seed=99/);
  const again = await openPage(browser.context, shared);
  await again.page.waitForFunction(() => /Simulated 4 gyros/.test(document.querySelector('#sim-status').textContent));
  assert.equal(await again.page.inputValue('#f-in-at'), '12.5');
  assert.equal(await hashOf(again.page), first);
  assert.deepEqual([...problems, ...again.problems], []);
  await page.close();
  await again.page.close();
});

test('a link with a key the form does not have is not run, and says what replaces it', async () => {
  const { page, problems } = await openPage(browser.context, server.url + '?gyros=4&bias_instability_deg_h=5&bias_corr_time_s=100');
  await page.waitForFunction(() => /Not run/.test(document.querySelector('#sim-status').textContent));
  const msg = await page.textContent('#sim-status');
  assert.match(msg, /bias_corr_time_s/);
  assert.match(msg, /gauss_markov_sigma_deg_h/);
  assert.match(msg, /gauss_markov_time_s/);
  assert.match(msg, /flicker coefficient B/);
  assert.equal(await page.inputValue('#f-gyros'), '4');
  assert.equal(await page.getAttribute('#fig5a', 'data-drawn'), null);
  assert.deepEqual(problems, []);
  await page.close();
});

test('after a run every chart canvas of the analysis has ink', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await drawn(page, '#fig9', { timeout: 30000 });
  const ids = await page.$$eval('canvas', (cs) => cs.map((c) => c.id));
  // Section 5 draws two canvases per gyro (its fitted model and the residuals; 8 gyros by default).
  const fits = ids.filter((id) => /^model-(fit|res)-\d+$/.test(id));
  assert.equal(fits.length, 2 * 8, fits.join());
  assert.deepEqual(ids.filter((id) => !fits.includes(id)).sort(), ['corr-allan', 'corr-paper', 'corr-truth', 'fig11', 'fig12', 'fig2', 'fig4', 'fig5a', 'fig5b', 'fig9', 'passport-accel', 'passport-gyro', 'whatif-fig11', 'whatif-rf']);
  // A simulation has gyros only: the passport's accelerometer chart is not shown.
  assert.equal(await page.isHidden('figure[data-chart="passport-accel"]'), true);
  for (const id of ids.filter((i) => i !== 'passport-accel')) {
    const inked = await inkedPixels(page, `#${id}`);
    assert.ok(inked > 2000, `${id}: only ${inked} non-white pixels`);
  }
  // Both correlation estimates come with a standard error for every pair (default: 8 gyros).
  const corr = await page.$$eval('table[data-result="correlation"] tbody tr', (trs) => trs.map((tr) => [...tr.children].map((c) => c.textContent)));
  assert.equal(corr.length, 28);
  for (const row of corr) {
    assert.match(row[2], /±/, `paper method ${row.join(' | ')}`);
    assert.match(row[4], /±/, `Allan covariance ${row.join(' | ')}`);
  }
  await screenshot(page, 'all-sections');
  assert.deepEqual(problems, []);
  await page.close();
});

test('no module of the page inserts HTML from strings', () => {
  for (const f of readdirSync(join(ROOT, 'www/js'))) {
    const text = readFileSync(join(ROOT, 'www/js', f), 'utf8');
    assert.doesNotMatch(text, /innerHTML|outerHTML|insertAdjacentHTML|document\.write/, f);
  }
});
