// The user's own files (CSV and .npy) are read and analysed in the page; a
// malformed file gives a clear message and leaves what was shown; text from a file is
// shown as text, never run as HTML.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { closeSync, mkdtempSync, openSync, readFileSync, writeFileSync, writeSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { ROOT, drawn, inkedPixels, launch, openPage, screenshot, serve } from './harness.mjs';

let server, browser, dir;
before(async () => {
  server = await serve();
  browser = await launch();
  dir = mkdtempSync(join(tmpdir(), 'gyroarray-data-'));
});
after(async () => { await browser?.close(); server?.stop(); });

// A small simulated log from the native CLI: 3 gyros, 10 Hz, 20 min.
function simulatedCsv() {
  const cfg = join(dir, 'cfg.json');
  writeFileSync(cfg, JSON.stringify({ sample_rate_hz: 10, duration_s: 1200, seed: 5, gyros: 3, arw_deg_rt_h: 0.5, rrw_deg_h_rt_h: 600, rrw_correlation: -0.2 }));
  const out = join(dir, 'log.csv');
  execFileSync('cargo', ['run', '-q', '-p', 'gyroarray-cli', '--', 'simulate', '--config', cfg, '--out', out], { cwd: ROOT });
  return out;
}

async function ready(page) {
  await drawn(page, '#fig9', { timeout: 30000 });
}

const clearStatus = (page) => page.evaluate(() => { document.querySelector('#data-status').textContent = ''; });

async function upload(page, path) {
  await clearStatus(page);
  await page.setInputFiles('#data-file', path);
  await page.waitForFunction(() => /Read \d+ channel|: .*\(the results shown before are kept\)/.test(document.querySelector('#data-status').textContent), null, { timeout: 30000 });
  return page.textContent('#data-status');
}

test('a CSV log is read, summarized, fused and analysed', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await ready(page);
  const status = await upload(page, simulatedCsv());
  assert.match(status, /Read 3 channels × 12,000 samples/);
  const summary = await page.textContent('table[data-result="data-summary"]');
  assert.match(summary, /gyro_1, gyro_2, gyro_3/);
  assert.match(summary, /10 Hz, from s stamps/);
  // A note says what to do in the page's words, never with a CLI flag.
  assert.match(summary, /°\/s assumed/);
  assert.doesNotMatch(summary + await page.textContent('#analysis-notes'), /--[a-z]/);
  assert.match(await page.textContent('#source'), /your file log\.csv/);
  // The identified single-gyro ARW lands near the simulated 0.5 °/√h.
  const arw = Number(await page.getAttribute('table[data-result="noise-terms"] tbody tr:first-child td:nth-child(2)', 'data-value'));
  assert.ok(Math.abs(arw - 0.5) < 0.05, `ARW ${arw}`);
  assert.ok(await inkedPixels(page, '#fig5b') > 5000, 'the fused output is drawn');
  await screenshot(page, 'data-csv');
  assert.deepEqual(problems, []);
  await page.close();
});

test('the page shows the numbers `gyroarray analyse` prints for the same file', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await ready(page);
  const log = simulatedCsv();
  await upload(page, log);
  // A file has no true correlation: its heatmap is not shown as an empty box.
  assert.equal(await page.isHidden('figure[data-chart="corr-truth"]'), true);
  assert.equal(await page.isVisible('figure[data-chart="fig9"]'), true);
  const cells = await page.$$eval('table[data-result="noise-terms"] tbody tr', (trs) => Object.fromEntries(
    trs.map((tr) => [tr.children[0].textContent, [...tr.children].slice(1).map((c) => (c.dataset.value === undefined ? null : Number(c.dataset.value)))])));
  const cli = JSON.parse(execFileSync('cargo', ['run', '-q', '-p', 'gyroarray-cli', '--', 'analyse', log, '--json'], { cwd: ROOT, maxBuffer: 1 << 28 }));
  assert.equal(cli.model.source, 'identified');
  const single = cells['single gyro (mean of 3)'];
  assert.equal(single[0], cli.single.arw_deg_rt_h.value);
  assert.equal(single[2], cli.single.rrw_deg_h_rt_h.value);
  for (const name of ['gyro_1', 'gyro_2', 'gyro_3']) {
    const ch = cli.channels[name];
    assert.deepEqual(cells[name].slice(0, 3), [ch.arw_deg_rt_h.value, ch.bias_drift_deg_h.value, ch.rrw_deg_h_rt_h.value], name);
    assert.equal(cells[name][4], ch.noise_density_deg_s_rt_hz.value, name);
  }
  for (const key of ['kalman', 'olc', 'mean']) {
    const c = cli.combined[key];
    assert.deepEqual(cells[c.name].slice(0, 3), [c.arw_deg_rt_h.value, c.bias_drift_deg_h.value, c.rrw_deg_h_rt_h.value], key);
    assert.equal(cells[c.name][5], c.rf.drift.measured.value, key);
    assert.equal(cells[c.name][6], c.rf.drift.theory, key);
  }
  // Every cell the page marks with a verdict (its span.verdict) reads as the CLI prints it
  // on that row's line, and the CLI prints no verdict the page leaves out.
  const judged = await page.$$eval('table[data-result="noise-terms"] tbody tr', (trs) => trs.map((tr) => [
    tr.children[0].textContent, [...tr.querySelectorAll('td')].filter((td) => td.querySelector('span.verdict[data-verdict]')).map((td) => td.textContent)]));
  const text = execFileSync('cargo', ['run', '-q', '-p', 'gyroarray-cli', '--', 'analyse', log], { cwd: ROOT, maxBuffer: 1 << 28, stdio: ['ignore', 'pipe', 'ignore'] }).toString();
  let shown = 0;
  for (const [label, tds] of judged) {
    const line = text.split('\n').find((l) => l.startsWith(`${label}  `));
    for (const td of tds) assert.ok(line.includes(td), `${td} in the CLI's ${line}`);
    const cliVerdicts = line.split('  ').map((s) => s.trim()).filter((s) => / \((?!r\)|m\))[^)]*\)$/.test(s) && !s.startsWith(label));
    assert.equal(cliVerdicts.length, tds.length, line);
    shown += tds.length;
  }
  assert.ok(shown > 0, 'no verdict shown');
  assert.deepEqual(problems, []);
  await page.close();
});

test('a two-minute array with no resolvable RRW gets the mean and the white-noise combination, and the filter once an RRW is typed', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await ready(page);
  const cfg = join(dir, 'short.json');
  writeFileSync(cfg, JSON.stringify({ sample_rate_hz: 120, duration_s: 120, seed: 9, gyros: 10, arw_deg_rt_h: 0.5 }));
  const log = join(dir, 'short.csv');
  execFileSync('cargo', ['run', '-q', '-p', 'gyroarray-cli', '--', 'simulate', '--config', cfg, '--out', log], { cwd: ROOT });
  await upload(page, log);
  const labels = () => page.$$eval('table[data-result="noise-terms"] tbody th', (ths) => ths.map((th) => th.textContent));
  let rows = await labels();
  assert.ok(rows.includes('mean of gyros') && rows.includes('optimal combination (white noise)'), rows.join(' | '));
  assert.ok(!rows.includes('virtual gyro (Kalman)'), rows.join(' | '));
  // The mean of 10 gyros has about √10 less ARW (its measured ARW RF within 3 standard errors).
  const row = (label) => page.$$eval('table[data-result="noise-terms"] tbody tr', (trs, l) => {
    const tr = trs.find((r) => r.children[0].textContent === l);
    return [...tr.children].map((c) => c.textContent);
  }, label);
  const meanRow = await row('mean of gyros');
  const [rf, se] = meanRow[8].split('±').map(Number);
  assert.ok(Math.abs(rf - Math.sqrt(10)) < 3 * se, `ARW RF ${meanRow[8]}`);
  // The mean's theory is √10 whatever the gyros' ARWs (their white noise taken as
  // independent), so it has no error; the optimal combination's weights carry the ARWs'
  // errors, and its theory shows one. Each is set against its measurement.
  const meanTheory = meanRow[9].match(/^([\d.]+) \((agrees|differs: see the notes)\)$/);
  assert.ok(meanTheory, meanRow[9]);
  assert.ok(Math.abs(Number(meanTheory[1]) - Math.sqrt(10)) < 5e-4, meanRow[9]);
  const olcTheory = (await row('optimal combination (white noise)'))[9].match(/^([\d.]+) ± ([\d.]+) \((agrees|differs: see the notes)\)$/);
  assert.ok(olcTheory && Number(olcTheory[2]) > 0, `optimal combination's ARW RF theory ${olcTheory}`);
  assert.match(await page.textContent('#analysis-notes'), /No Kalman filter/);
  // No RRW to resolve: no heatmap of numbers that look like answers, and the table says so.
  assert.equal(await page.getAttribute('#corr-allan', 'data-drawn'), null);
  assert.match(await page.textContent('table[data-result="correlation"]'), /not resolved|no estimate/);
  assert.match(await page.textContent('table[data-result="data-summary"]'), /type an RRW/);
  await page.fill('#data-rrw', '600');
  await clearStatus(page);
  await page.click('#data-analyse');
  await page.waitForFunction(() => /Read \d/.test(document.querySelector('#data-status').textContent));
  rows = await labels();
  assert.ok(rows.includes('virtual gyro (Kalman)'), rows.join(' | '));
  assert.match(await page.textContent('table[data-result="data-summary"]'), /600 °\/h\/√h as typed/);
  await screenshot(page, 'data-short-record');
  assert.deepEqual(problems, []);
  await page.close();
});

test('an .npy file needs a rate and is then analysed, and the next .npy asks for its own', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await ready(page);
  const npy = join(ROOT, 'tests/fixtures/npy/c_order_5x3.npy');
  // Five samples are too few for an Allan analysis: the message says so and the page keeps
  // the simulation's results; then a longer array analyses.
  let status = await upload(page, npy);
  assert.match(status, /sample rate/);
  assert.match(await page.textContent('[data-err="sample_rate"]'), /^sample rate: an \.npy file stores no time/);
  await page.fill('#data-rate', '100');
  await clearStatus(page);
  await page.click('#data-analyse');
  await page.waitForFunction(() => /kept|Read \d/.test(document.querySelector('#data-status').textContent));
  status = await page.textContent('#data-status');
  assert.match(status, /kept|Read 3/);
  // A 2-channel random-walk + white-noise array written as .npy by hand.
  const n = 20000, ch = 2;
  const header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + n + ', ' + ch + '), }';
  const pad = 64 - ((10 + header.length + 1) % 64);
  const head = header + ' '.repeat(pad % 64) + '\n';
  const buf = Buffer.alloc(10 + head.length + 8 * n * ch);
  buf.write('\x93NUMPY', 0, 'latin1'); buf[6] = 1; buf[7] = 0; buf.writeUInt16LE(head.length, 8); buf.write(head, 10, 'latin1');
  let seed = 1; const rnd = () => { seed = (seed * 48271) % 2147483647; return seed / 2147483647 - 0.5; };
  const b = [0, 0];
  for (let k = 0; k < n; k++) for (let c = 0; c < ch; c++) { b[c] += 0.001 * rnd(); buf.writeDoubleLE(b[c] + 0.01 * rnd(), 10 + head.length + 8 * (k * ch + c)); }
  const file = join(dir, 'walk.npy');
  writeFileSync(file, buf);
  // A second .npy does not take the first one's 100 Hz: the rate field is emptied and the
  // file asks for its own rate, beside the field, which is marked required.
  status = await upload(page, file);
  assert.match(status, /^walk\.npy: sample rate: an \.npy file stores no time/);
  assert.equal(await page.inputValue('#data-rate'), '');
  assert.match(await page.textContent('[data-err="sample_rate"]'), /^sample rate: an \.npy file stores no time/);
  assert.equal(await page.getAttribute('#data-rate', 'aria-invalid'), 'true');
  assert.equal(await page.$eval('#data-rate', (el) => el.required && document.activeElement === el), true);
  await page.fill('#data-rate', '50');
  await clearStatus(page);
  await page.click('#data-analyse');
  await page.waitForFunction(() => /kept|Read \d/.test(document.querySelector('#data-status').textContent));
  assert.match(await page.textContent('#data-status'), /Read 2 channels × 20,000 samples/);
  const summary = await page.textContent('table[data-result="data-summary"]');
  assert.match(summary, /\.npy/);
  assert.match(summary, /\b50 Hz/);
  assert.equal(await page.textContent('[data-err="sample_rate"]'), '');
  assert.equal(await page.getAttribute('#data-rate', 'aria-invalid'), null);
  // A rate typed before a file is taken is that file's.
  const again = join(dir, 'walk-25hz.npy');
  writeFileSync(again, buf);
  await page.fill('#data-rate', '25');
  status = await upload(page, again);
  assert.match(status, /Read 2 channels × 20,000 samples/);
  assert.match(await page.textContent('table[data-result="data-summary"]'), /\b25 Hz/);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a malformed file gives a clear message and the previous results stay', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await ready(page);
  const before = await page.textContent('table[data-result="noise-terms"]');
  const pixels = await inkedPixels(page, '#fig9');
  const bad = join(dir, 'bad.csv');
  writeFileSync(bad, 'time_s,a,b\n0,1,2\n0.1,1,x2\n0.2,1,2\n');
  const status = await upload(page, bad);
  assert.match(status, /line 3, column 3: 'x2' is not a number/);
  assert.equal(await page.textContent('table[data-result="noise-terms"]'), before);
  assert.equal(await inkedPixels(page, '#fig9'), pixels);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a header with an HTML/script payload is shown as text and nothing runs', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await ready(page);
  await page.evaluate(() => { window.__pwned = false; });
  const src = readFileSync(simulatedCsv(), 'utf8').split('\n');
  const payload = '<img src=x onerror="window.__pwned=true">';
  src[0] = `time_s,${payload},<script>window.__pwned=true</script>,gyro_3,true_rate`;
  const file = join(dir, 'evil.csv');
  writeFileSync(file, src.join('\n'));
  const status = await upload(page, file);
  assert.match(status, /Read 3 channel/);
  assert.equal(await page.evaluate(() => window.__pwned), false);
  assert.equal(await page.locator('img[src="x"]').count(), 0);
  assert.match(await page.textContent('table[data-result="data-summary"]'), /<img src=x onerror/);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a EuRoC imu0/data.csv: channels listed with units, the gyros analysed as the CLI does', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await ready(page);
  const euroc = join(ROOT, 'tests/fixtures/logs/euroc_imu0.csv');
  const status = await upload(page, euroc);
  assert.match(status, /Read 3 channels × 1,995 samples/);
  const labels = await page.$$eval('#data-channels label', (ls) => ls.map((l) => [l.textContent, l.querySelector('input').checked, l.querySelector('input').disabled]));
  assert.equal(labels.length, 6);
  assert.match(labels[0][0], /w_RS_S_x \(rad\/s, header; analysed\), (99\.9|100\.0)\d* Hz/);
  assert.deepEqual(labels.map((l) => l[1]), [true, true, true, false, false, false]);
  assert.deepEqual(labels.map((l) => l[2]), [false, false, false, true, true, true]);
  const summary = await page.textContent('table[data-result="data-summary"]');
  assert.match(summary, /EuRoC/);
  assert.match(summary, /from ns stamps \(the header says ns\)/);
  assert.match(summary, /gaps: 2, 5 samples missing/);
  // The channel list gives the summary's rate, written the same way.
  const rate = /([\d.]+) Hz, from ns stamps/.exec(summary)[1];
  for (const [text] of labels) assert.ok(text.endsWith(`, ${rate} Hz`), `${text} against the summary's ${rate} Hz`);
  const cells = await page.$$eval('table[data-result="noise-terms"] tbody tr', (trs) => Object.fromEntries(
    trs.map((tr) => [tr.children[0].textContent, [...tr.children].slice(1).map((c) => (c.dataset.value === undefined ? null : Number(c.dataset.value)))])));
  const cli = JSON.parse(execFileSync('cargo', ['run', '-q', '-p', 'gyroarray-cli', '--', 'analyse', euroc, '--json'], { cwd: ROOT, maxBuffer: 1 << 28, stdio: ['ignore', 'pipe', 'ignore'] }));
  assert.deepEqual(cli.gaps.map((g) => g.missing), [3, 2]);
  const x = cli.channels.w_RS_S_x;
  assert.deepEqual(cells.w_RS_S_x.slice(0, 3), [x.arw_deg_rt_h?.value ?? null, x.bias_drift_deg_h.value, x.rrw_deg_h_rt_h?.value ?? null]);
  await page.setViewportSize({ width: 1280, height: 900 });
  await page.locator('#data').screenshot({ path: join(ROOT, 'tests/e2e/artifacts/data-euroc-1280.png') });
  await page.setViewportSize({ width: 390, height: 844 });
  await page.locator('#data').screenshot({ path: join(ROOT, 'tests/e2e/artifacts/data-euroc-390.png') });
  // On a phone every channel's label, its rate included, lies inside the list (it wraps).
  const cut = await page.$$eval('#data-channels label', (ls) => {
    const form = document.getElementById('data-form').getBoundingClientRect();
    return ls.filter((l) => l.getBoundingClientRect().right > Math.min(form.right, document.documentElement.clientWidth) + 0.5).map((l) => l.textContent);
  });
  assert.deepEqual(cut, []);
  // Re-analysed with only the y gyro ticked: the file is kept.
  await page.setViewportSize({ width: 1200, height: 900 });
  await page.uncheck('#data-channels input[value="1"]');
  await page.uncheck('#data-channels input[value="3"]');
  await clearStatus(page);
  await page.click('#data-analyse');
  await page.waitForFunction(() => /Read \d+ channel|kept/.test(document.querySelector('#data-status').textContent), null, { timeout: 30000 });
  assert.match(await page.textContent('#data-status'), /Read 1 channel /);
  assert.deepEqual(problems, []);
  await page.close();
});

// A 100 Hz, 200 s CSV of gyros gx, gy, gz from a fixed sequence (no seed to trust);
// `third(i, noise)` gives row i's gz field.
function threeGyroCsv(name, seed, third) {
  const rows = ['time_s,gx,gy,gz'];
  let s = seed;
  const noise = () => { s = (s * 1103515245 + 12345) % 2147483648; return ((s / 2147483648 - 0.5) * 0.02).toFixed(6); };
  for (let i = 0; i < 20000; i++) rows.push(`${(i / 100).toFixed(2)},${noise()},${noise()},${third(i, noise)}`);
  const file = join(dir, name);
  writeFileSync(file, rows.join('\n') + '\n');
  return file;
}

test('a channel that cannot be analysed (constant) is named, the channels are listed to untick it, and the rest is analysed', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await ready(page);
  const before = await page.textContent('table[data-result="noise-terms"]');
  // Two noisy gyros and a constant one.
  const file = threeGyroCsv('constant.csv', 12345, () => '0.5');
  // Before a file: no empty channel or topic list on the page.
  assert.equal(await page.isVisible('#data-channels'), false);
  assert.equal(await page.isVisible('#data-topics'), false);
  const status = await upload(page, file);
  assert.match(status, /gz: allan curve: adev\[0\] = 0/);
  assert.match(status, /gz is constant \(0\.500000 °\/s at every sample\)/);
  assert.doesNotMatch(status, /--[a-z]/);
  assert.match(status, /Untick a channel in the list above/);
  assert.match(status, /the results shown before are kept/);
  assert.equal(await page.textContent('table[data-result="noise-terms"]'), before);
  const labels = await page.$$eval('#data-channels label', (ls) => ls.map((l) => [l.textContent, l.querySelector('input').checked]));
  assert.deepEqual(labels.map(([t, c]) => [t.split(' ')[2], c]), [['gx', true], ['gy', true], ['gz', true]]);
  assert.equal(await page.isVisible('#data-channels'), true);
  assert.equal(await page.isVisible('#data-topics'), false, 'a CSV has no topics to tick');
  await page.uncheck('#data-channels input[value="3"]');
  await clearStatus(page);
  await page.click('#data-analyse');
  await page.waitForFunction(() => /Read \d+ channel|kept/.test(document.querySelector('#data-status').textContent), null, { timeout: 30000 });
  assert.match(await page.textContent('#data-status'), /Read 2 channels × 20,000 samples/);
  assert.match(await page.textContent('table[data-result="data-summary"]'), /gx, gy/);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a file refused at a late line lists its channels from the header, so the faulty one can be unticked', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await ready(page);
  const before = await page.textContent('table[data-result="noise-terms"]');
  const file = threeGyroCsv('late-text.csv', 777, (i, noise) => (i === 15000 ? 'n/a' : noise()));
  const status = await upload(page, file);
  assert.match(status, /line 15002, column 4: 'n\/a' is not a number/);
  assert.match(status, /Untick a channel in the list above/);
  assert.equal(await page.textContent('table[data-result="noise-terms"]'), before);
  // Listed from the header: names, units, the default choice; no rates (nothing was read).
  const labels = await page.$$eval('#data-channels label', (ls) => ls.map((l) => [l.textContent, l.querySelector('input').checked]));
  assert.deepEqual(labels, [[' 1 gx (°/s, assumed; analysed)', true], [' 2 gy (°/s, assumed; analysed)', true], [' 3 gz (°/s, assumed; analysed)', true]]);
  await page.uncheck('#data-channels input[value="3"]');
  await clearStatus(page);
  await page.click('#data-analyse');
  await page.waitForFunction(() => /Read \d+ channel|kept/.test(document.querySelector('#data-status').textContent), null, { timeout: 30000 });
  assert.match(await page.textContent('#data-status'), /Read 2 channels × 20,000 samples/);
  // Where no choice of channels helps (no data rows), the error alone, and no list.
  const empty = join(dir, 'header-only.csv');
  writeFileSync(empty, 'time_s,gx,gy,gz\n');
  const refused = await upload(page, empty);
  assert.match(refused, /header-only\.csv: the file has 0 data rows; a record needs at least 2 \(the results shown before are kept\)/);
  assert.equal(await page.isVisible('#data-channels'), false);
  assert.deepEqual(problems, []);
  await page.close();
});

// A 3-gyro, 100 Hz CSV of `rows` rows (38 MB for 10⁶), written a block at a time.
function bigCsv(name, rows) {
  const file = join(dir, name);
  const fd = openSync(file, 'w');
  writeSync(fd, 'time_s,gx,gy,gz\n');
  let s = 99;
  const noise = () => { s = (s * 1103515245 + 12345) % 2147483648; return ((s / 2147483648 - 0.5) * 0.02).toFixed(6); };
  for (let i0 = 0; i0 < rows; i0 += 100000) {
    const block = [];
    for (let i = i0; i < Math.min(rows, i0 + 100000); i++) block.push(`${(i / 100).toFixed(2)},${noise()},${noise()},${noise()}\n`);
    writeSync(fd, block.join(''));
  }
  closeSync(fd);
  return file;
}

// A file of 38 MB (three of the worker's 16 MiB pieces) read with each piece held back 1.5 s
// in the worker (its FileReaderSync slowed), so the reading takes seconds whatever the
// machine: the bar and the line show the bytes, the rate and the time left; Cancel stops the
// reading, the results of the file before stay, and the page reads the next file.
test('a big file shows its progress in bytes, rate and time left; Cancel keeps what was shown', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await ready(page);
  assert.match(await upload(page, threeGyroCsv('small.csv', 4242, (i, noise) => noise())), /Read 3 channels × 20,000 samples/);
  const summary = await page.textContent('table[data-result="data-summary"]');
  const terms = await page.textContent('table[data-result="noise-terms"]');
  assert.equal(await page.isVisible('#data-cancel'), false);
  const big = bigCsv('big.csv', 1000000);
  const slowed = page.workers();
  const ended = Promise.race(slowed.map((w) => new Promise((resolve) => w.once('close', resolve))));
  for (const w of slowed) {
    await w.evaluate(() => {
      const read = FileReaderSync.prototype.readAsArrayBuffer;
      FileReaderSync.prototype.readAsArrayBuffer = function slowed(blob) {
        const until = performance.now() + 1500;
        while (performance.now() < until);
        return read.call(this, blob);
      };
    });
  }
  await clearStatus(page);
  await page.setInputFiles('#data-file', big);
  await page.waitForFunction(() => /^big\.csv: reading: \d+ of 3\d MB \(\d+ %\), \d+ MB\/s, \d+ s left…$/.test(document.querySelector('#data-status').textContent), null, { timeout: 30000 });
  const fraction = await page.$eval('#data-progress', (b) => b.value);
  assert.ok(fraction > 0 && fraction < 1, `the bar at ${fraction}`);
  assert.equal(await page.isVisible('#data-cancel'), true);
  await page.click('#data-cancel');
  assert.equal(await page.textContent('#data-status'), 'big.csv: cancelled (the results shown before are kept).');
  // The reading worker is ended, not left to finish.
  await Promise.race([ended, new Promise((_, reject) => setTimeout(() => reject(new Error('no worker ended')), 5000))]);
  assert.equal(await page.isVisible('#data-progress'), false);
  assert.equal(await page.isVisible('#data-cancel'), false);
  assert.equal(await page.textContent('table[data-result="data-summary"]'), summary);
  assert.equal(await page.textContent('table[data-result="noise-terms"]'), terms);
  // A fresh worker reads the next file at full speed.
  assert.match(await upload(page, threeGyroCsv('next.csv', 77, (i, noise) => noise())), /Read 3 channels × 20,000 samples/);
  assert.notEqual(await page.textContent('table[data-result="data-summary"]'), summary);
  assert.deepEqual(problems, []);
  await page.close();
});
