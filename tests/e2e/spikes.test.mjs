// A log with spikes: the page says how many and when, and which terms they change.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { ROOT, drawn, launch, openPage, serve } from './harness.mjs';

let server, browser, dir;
before(async () => {
  server = await serve();
  browser = await launch();
  dir = mkdtempSync(join(tmpdir(), 'gyroarray-spikes-'));
});
after(async () => { await browser?.close(); server?.stop(); });

test('spikes in a log are reported with the terms they change', async () => {
  const cfg = join(dir, 'cfg.json');
  writeFileSync(cfg, JSON.stringify({ sample_rate_hz: 10, duration_s: 1200, seed: 7, gyros: 3, arw_deg_rt_h: 0.5, rrw_deg_h_rt_h: 600, rrw_correlation: -0.2 }));
  const clean = join(dir, 'clean.csv');
  execFileSync('cargo', ['run', '-q', '-p', 'gyroarray-cli', '--', 'simulate', '--config', cfg, '--out', clean], { cwd: ROOT });
  // 10 °/s added to gyro_2 (the third column) at three rows: about 400 times its noise.
  const lines = readFileSync(clean, 'utf8').split('\n');
  const header = lines.findIndex((l) => /gyro_2/.test(l));
  const col = lines[header].split(',').indexOf('gyro_2');
  for (const row of [1000, 5000, 9000]) {
    const f = lines[header + 1 + row].split(',');
    f[col] = String(Number(f[col]) + 10);
    lines[header + 1 + row] = f.join(',');
  }
  const spiked = join(dir, 'spiked.csv');
  writeFileSync(spiked, lines.join('\n'));
  const { page, problems } = await openPage(browser.context, server.url);
  await drawn(page, '#fig9', { timeout: 30000 });
  await page.setInputFiles('#data-file', spiked);
  await page.waitForFunction(() => /Read \d+ channel/.test(document.querySelector('#data-status').textContent), null, { timeout: 30000 });
  await page.waitForFunction(() => /Spikes/.test(document.querySelector('#analysis-notes').textContent), null, { timeout: 30000 });
  const notes = await page.textContent('#analysis-notes');
  assert.match(notes, /gyro_2 3 spikes \(at 100\.000, 500\.000, 900\.000 s\)/);
  assert.match(notes, /These change by more than 2 combined standard errors: gyro_2 ARW/);
  // Only gyro_2 is analysed again; its gaps cut its longest stretch from 12000 samples to
  // 3999, so its longest octave τ from 4096 to 1024 samples of 0.1 s, and the note says so.
  assert.match(notes, /gyro_2's gaps shorten its longest τ from 409\.6 to 102\.4 s/);
  assert.doesNotMatch(notes, /gyro_[13] (ARW|bias drift|RRW|noise density)/);
  assert.doesNotMatch(notes, /gyro_1 \d+ spike/);
  assert.deepEqual(problems, []);
  await page.close();
});
