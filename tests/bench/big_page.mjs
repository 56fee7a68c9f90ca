// The page on a big file: drops FILE on the page in headless Chromium and reports, as JSON
// on stdout, the time from the drop to the results (ms), the progress fractions the page
// showed while reading (and when the reading ended: read_ms), the worker's wasm memory at
// the end (bytes; it only grows, so this is its peak) and the peak RSS of the largest
// Chromium process (the renderer running the page and its worker; sampled every 200 ms) and
// the CPU time Chromium's processes used meanwhile (steadier than the wall time on a busy machine).
// With --euroc-duration S instead of FILE it writes an S-second, 400 Hz EuRoC CSV under
// target/tmp first (tests/bench/euroc_big.py; 28800: the 8 h file of BENCHMARKS.md's
// "Hours-long logs", 1.26 GB) and deletes it after the runs.
//
//     node tests/bench/big_page.mjs FILE [--repeat 3]
//     node tests/bench/big_page.mjs --euroc-duration 28800 [--repeat 3]
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, readdirSync, rmSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT, launch, openPage, serve } from '../e2e/harness.mjs';

const arg = (name) => { const i = process.argv.indexOf(name); return i < 0 ? null : process.argv[i + 1]; };
const repeat = Number(arg('--repeat') || 3);
const duration = arg('--euroc-duration');
let file = process.argv[2];
if (duration) {
  mkdirSync(join(ROOT, 'target', 'tmp'), { recursive: true });
  file = join(ROOT, 'target', 'tmp', `euroc_${duration}s_page.csv`);
  // The venv tests/bench/big_files.py makes (numpy, pandas), else python3.
  const venv = join(ROOT, 'target', 'bench', 'venv', 'bin', 'python');
  if (!existsSync(file)) execFileSync(existsSync(venv) ? venv : 'python3', [join(ROOT, 'tests', 'bench', 'euroc_big.py'), file, '--duration', duration], { stdio: 'inherit' });
}

// The processes below this one (Chromium's), by /proc's parent links.
function descendants() {
  const parent = new Map();
  for (const d of readdirSync('/proc')) {
    if (!/^\d+$/.test(d)) continue;
    try { parent.set(d, readFileSync(`/proc/${d}/stat`, 'utf8').replace(/^.*\) /, '').split(' ')[1]); } catch { /* gone */ }
  }
  const mine = new Set([String(process.pid)]);
  for (let grew = true; grew;) {
    grew = false;
    for (const [p, pp] of parent) if (!mine.has(p) && mine.has(pp)) { mine.add(p); grew = true; }
  }
  mine.delete(String(process.pid));
  return [...mine];
}

// CPU seconds (user + system) the processes below this one have used so far.
function cpuSeconds() {
  let ticks = 0;
  for (const p of descendants()) {
    try {
      const f = readFileSync(`/proc/${p}/stat`, 'utf8').replace(/^.*\) /, '').split(' ');
      ticks += Number(f[11]) + Number(f[12]);
    } catch { /* gone */ }
  }
  return ticks / 100; // USER_HZ
}

function largestRss() {
  let most = 0;
  for (const p of descendants()) {
    try {
      const kb = Number(/VmRSS:\s+(\d+)/.exec(readFileSync(`/proc/${p}/status`, 'utf8'))?.[1] ?? 0);
      most = Math.max(most, kb * 1024);
    } catch { /* gone */ }
  }
  return most;
}

const server = await serve();
const browser = await launch();
const runs = [];
try {
  for (let r = 0; r < repeat; r++) {
    const { page, problems } = await openPage(browser.context, server.url);
    await page.waitForSelector('#fig9[data-drawn="true"]', { timeout: 120000 });
    await page.evaluate(() => {
      window.__seen = [];
      const bar = document.getElementById('data-progress');
      // Each change of the bar: [ms since the drop began, fraction read, or null once analysing].
      new MutationObserver(() => { if (!bar.hidden) window.__seen.push([performance.now() - window.__t0, bar.hasAttribute('value') ? bar.value : null]); })
        .observe(bar, { attributes: true });
    });
    let peakRss = largestRss();
    const sampler = setInterval(() => { peakRss = Math.max(peakRss, largestRss()); }, 200);
    const cpu0 = cpuSeconds();
    const t0 = Date.now();
    await page.evaluate(() => { window.__t0 = performance.now(); });
    await page.setInputFiles('#data-file', file);
    await page.waitForFunction(() => /Read \d+ channel|kept\)/.test(document.querySelector('#data-status').textContent), null, { timeout: 600000, polling: 50 });
    const ms = Date.now() - t0;
    const cpuS = cpuSeconds() - cpu0;
    clearInterval(sampler);
    const status = await page.textContent('#data-status');
    const wasm = Number(await page.getAttribute('#data-status', 'data-wasm-bytes'));
    const seen = await page.evaluate(() => window.__seen);
    const analysing = seen.find(([, f]) => f === null);
    runs.push({ ms, read_ms: analysing ? Math.round(analysing[0]) : null, status, wasm_memory_bytes: wasm, peak_rss_bytes: peakRss, cpu_s: Math.round(cpuS * 100) / 100, progress: seen, problems });
    await page.close();
  }
} finally {
  await browser.close();
  server.stop();
  if (duration && !process.argv.includes('--keep')) rmSync(file, { force: true });
}
const sorted = runs.map((r) => r.ms).sort((a, b) => a - b);
console.log(JSON.stringify({ file, median_ms: sorted[Math.floor(sorted.length / 2)], runs }, null, 1));
