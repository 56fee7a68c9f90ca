// The page at its record limit of 5·10⁷ values (1 gyro × 5·10⁷ samples, 8 × 6.25·10⁶), from a
// simulation and from an uploaded .npy written here: each run ends in results or in a
// message that says what to do, never in "internal error in the module". Slow: each case
// simulates or reads 400 MB of samples in the page (minutes on a shared 2-core machine).
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { closeSync, mkdtempSync, openSync, rmSync, writeSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { drawn, launch, openPage, serve } from './harness.mjs';

const LIMIT = 50_000_000;
const CASE_MS = 20 * 60 * 1000;

let server, browser, dir;
before(async () => {
  server = await serve();
  browser = await launch();
  dir = mkdtempSync(join(tmpdir(), 'gyroarray-limits-'));
});
after(async () => { await browser?.close(); server?.stop(); rmSync(dir, { recursive: true, force: true }); });

async function simulate(page, gyros, rate, duration) {
  await page.fill('#f-gyros', String(gyros));
  await page.fill('#f-rate', String(rate));
  await page.fill('#f-duration', String(duration));
  await page.fill('#f-rrw-rho', '0');
  await page.fill('#f-arw-rho', '0');
  await page.evaluate(() => { document.querySelector('#sim-status').textContent = ''; });
  await page.click('#simulate');
  await page.waitForFunction(() => /Simulated \d|failed|Cancelled/.test(document.querySelector('#sim-status').textContent)
    || document.querySelector('#sim-form .err:not(:empty), form .form-err:not(:empty)'), null, { timeout: CASE_MS, polling: 1000 });
  return page.textContent('#sim-status');
}

// An .npy of `rows` × `cols` float64 (C order): a random walk plus white noise per channel.
function writeNpy(path, rows, cols) {
  const header = `{'descr': '<f8', 'fortran_order': False, 'shape': (${rows}, ${cols}), }`;
  const pad = (64 - ((10 + header.length + 1) % 64)) % 64;
  const head = Buffer.alloc(10 + header.length + pad + 1);
  head.write('\x93NUMPY', 0, 'latin1'); head[6] = 1; head[7] = 0;
  head.writeUInt16LE(header.length + pad + 1, 8);
  head.write(header + ' '.repeat(pad) + '\n', 10, 'latin1');
  const fd = openSync(path, 'w');
  writeSync(fd, head);
  let seed = 12345;
  const rnd = () => { seed = (seed * 48271) % 2147483647; return seed / 2147483647 - 0.5; };
  const walk = new Float64Array(cols);
  const chunkRows = 1 << 18;
  for (let r0 = 0; r0 < rows; r0 += chunkRows) {
    const n = Math.min(chunkRows, rows - r0);
    const block = new Float64Array(n * cols);
    for (let k = 0; k < n; k++) {
      for (let c = 0; c < cols; c++) {
        walk[c] += 1e-4 * rnd();
        block[k * cols + c] = walk[c] + 0.05 * rnd();
      }
    }
    writeSync(fd, new Uint8Array(block.buffer));
  }
  closeSync(fd);
}

async function uploadNpy(page, path, rate) {
  await page.fill('#data-rate', String(rate));
  await page.evaluate(() => { document.querySelector('#data-status').textContent = ''; });
  await page.setInputFiles('#data-file', path);
  await page.waitForFunction(() => /Read \d+ channel|\(the results shown before are kept\)/.test(document.querySelector('#data-status').textContent), null, { timeout: CASE_MS, polling: 1000 });
  return page.textContent('#data-status');
}

for (const [gyros, samples, rate] of [[1, LIMIT, 1000], [8, LIMIT / 8, 1000]]) {
  test(`a simulation of ${gyros} × ${samples.toLocaleString('en')} samples: results or a clear message`, { timeout: CASE_MS }, async () => {
    const { page } = await openPage(browser.context, server.url);
    await drawn(page, '#fig9', { timeout: 60000 });
    const status = await simulate(page, gyros, rate, samples / rate);
    console.log(`simulation ${gyros} × ${samples}: ${status}`);
    assert.doesNotMatch(status, /internal error/);
    assert.match(status, new RegExp(`Simulated ${gyros} gyros? × ${samples.toLocaleString('en')} samples`));
    await drawn(page, '#fig9');
    // Its CSV (5·10⁷ values and more: over 10⁹ characters) is refused with what to do.
    await page.click('#export-csv');
    await page.waitForFunction(() => /CSV export failed|CSV written/.test(document.querySelector('#sim-status').textContent), null, { timeout: 60000 });
    const csv = await page.textContent('#sim-status');
    assert.doesNotMatch(csv, /internal error/);
    assert.match(csv, /CSV export failed: this run's CSV would hold \d+ values .*gyroarray simulate --config/);
    await page.close();
  });

  test(`an uploaded .npy of ${gyros} × ${samples.toLocaleString('en')} samples: results or a clear message`, { timeout: CASE_MS }, async () => {
    const path = join(dir, `limit-${gyros}.npy`);
    writeNpy(path, samples, gyros);
    const { page } = await openPage(browser.context, server.url);
    await drawn(page, '#fig9', { timeout: 60000 });
    const status = await uploadNpy(page, path, rate);
    console.log(`upload ${gyros} × ${samples}: ${status}`);
    rmSync(path);
    assert.doesNotMatch(status, /internal error/);
    assert.match(status, new RegExp(`Read ${gyros} channels? × ${samples.toLocaleString('en')} samples`));
    await page.close();
  });
}
