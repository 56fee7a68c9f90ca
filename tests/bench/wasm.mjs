// Times the core's operations inside wasm in headless Chromium (www/bench.html, which loads
// the bench module www/bench-pkg/ that `make bench-wasm` builds),
// prints them beside the native `gyroarray-bench --json` numbers as ratios, and measures
// the page itself: wasm size gzipped, load until interactive, and each preset's run
// (simulate + analyse + draw) as the page reports it.
//
//   node tests/bench/wasm.mjs [--sizes 1e5,1e6,1e7] [--repeat 5] [--ops a,b]
//                             [--native native.json] [--out wasm.json] [--page-runs 3]
//
// Without --native the native numbers are measured first with $GYROARRAY_BENCH (default
// target/release/gyroarray-bench). Each size runs in a fresh page, so each starts with a fresh
// module and its memory figure is that size's high-water mark. Not a test: no assertions.
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { gzipSync } from 'node:zlib';
import { ROOT, launch, serve } from '../e2e/harness.mjs';

const PAGE_PRESETS = ['table1-rho0', 'table1-rho0.2', 'table1-rho-0.13', 'table1-rho-0.142', 'experiment'];
const PAPER_BUTTONS = ['table1', 'table5'];

function options(argv) {
  const o = { sizes: '1e5,1e6,1e7', repeat: '5', ops: '', native: '', out: '', 'page-runs': '3' };
  for (let i = 0; i < argv.length; i += 2) {
    const key = argv[i].replace(/^--/, '');
    if (!(key in o) || argv[i + 1] === undefined) throw new Error(`unknown or incomplete option ${argv[i]}`);
    o[key] = argv[i + 1];
  }
  return o;
}

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  const n = s.length;
  return n % 2 ? s[(n - 1) / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
};
const fmt = (s) => (s == null ? '—' : s < 1e-3 ? `${(s * 1e6).toFixed(1)} µs` : `${(s * 1e3).toFixed(2)} ms`);

function nativeResults(o) {
  if (o.native) return JSON.parse(readFileSync(o.native, 'utf8'));
  const bin = process.env.GYROARRAY_BENCH ?? join(ROOT, 'target', 'release', 'gyroarray-bench');
  const args = ['--json', '--sizes', o.sizes, '--repeat', o.repeat];
  if (o.ops) args.push('--ops', o.ops);
  return JSON.parse(execFileSync(bin, args, { encoding: 'utf8', maxBuffer: 1 << 26 }));
}

async function benchPage(context, url, query) {
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(`${url}bench.html?${query}`);
  await page.waitForSelector('body[data-done="true"]', { timeout: 0 });
  const results = await page.evaluate(() => window.benchResults);
  await page.close();
  for (const e of errors) results.push({ error: e });
  return results;
}

/** Load until interactive, and each preset's run as the page's status reports it. */
async function pageTimings(context, url, runs) {
  const page = await context.newPage();
  await page.addInitScript(() => {
    window.__statusLog = [];
    new MutationObserver(() => {
      if (document.body?.dataset.ready === 'true' && window.__readyAt === undefined) window.__readyAt = performance.now();
      const s = document.getElementById('sim-status');
      if (s && s.textContent !== window.__statusLog.at(-1)?.text) window.__statusLog.push({ t: performance.now(), text: s.textContent });
    }).observe(document, { subtree: true, childList: true, attributes: true, characterData: true });
  });
  await page.goto(url);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  const nav = await page.evaluate(() => {
    const n = performance.getEntriesByType('navigation')[0];
    return { ready_ms: window.__readyAt, dom_content_loaded_ms: n.domContentLoadedEventEnd, load_ms: n.loadEventEnd };
  });
  const done = /Simulated (\d+) gyros × ([\d,]+) samples .* in (\d+) ms/;
  await page.waitForFunction((re) => new RegExp(re).test(document.getElementById('sim-status').textContent), done.source);
  const first = await page.evaluate(() => window.__statusLog.find((e) => /Simulated/.test(e.text)));
  const presets = {};
  for (const name of PAGE_PRESETS) {
    const ms = [];
    for (let r = 0; r < runs; r++) {
      await page.selectOption('#preset', '');
      await page.evaluate(() => { window.__statusLog = []; });
      await page.selectOption('#preset', name);
      await page.waitForFunction((re) => window.__statusLog.some((e) => new RegExp(re).test(e.text)), done.source, { timeout: 120000 });
      const text = await page.evaluate((re) => window.__statusLog.find((e) => new RegExp(re).test(e.text)).text, done.source);
      ms.push(Number(done.exec(text)[3]));
    }
    presets[name] = { median_ms: median(ms), runs_ms: ms };
  }
  // Section 8's buttons: "Table 1 (all four ρ)" simulates, fuses, and runs Allan and
  // identify for each ρ in the 'paper' worker, then fills the table; the first click also
  // starts that worker.
  const paper = {};
  const computed = /computed in (\d+) ms/;
  for (const name of PAPER_BUTTONS) {
    const ms = [];
    for (let r = 0; r < runs + 1; r++) {
      await page.evaluate(() => { document.getElementById('paper-status').textContent = ''; });
      await page.click(`[data-preset="${name}"]`);
      await page.waitForFunction((re) => new RegExp(re).test(document.getElementById('paper-status').textContent), computed.source, { timeout: 120000 });
      ms.push(Number(computed.exec(await page.textContent('#paper-status'))[1]));
    }
    paper[name] = { first_click_ms: ms[0], median_ms: median(ms.slice(1)), runs_ms: ms.slice(1) };
  }
  await page.close();
  return { ...nav, first_run_status: first?.text, first_run_done_ms: first?.t, presets, paper };
}

async function main() {
  const o = options(process.argv.slice(2));
  const native = nativeResults(o);
  // The first view's module (the log readers' module, gyroarray_web_logs, comes on first use).
  const wasmBytes = readFileSync(join(ROOT, 'www', 'pkg', 'gyroarray_web_bg.wasm'));
  const server = await serve();
  const browser = await launch();
  const wasm = [];
  try {
    // The native run's operations, in its order (the same names as the wasm module's): those
    // run at the sizes in a page per size, then the preset runs (their own size) in one more.
    const ops = [...new Set(native.results.map((r) => r.op))].join(',');
    for (const n of o.sizes.split(',')) {
      const q = new URLSearchParams({ sizes: n, repeat: o.repeat, ops, part: 'scaled' });
      wasm.push(...await benchPage(browser.context, server.url, q.toString()));
    }
    const q = new URLSearchParams({ ops, repeat: o.repeat, part: 'fixed' });
    wasm.push(...await benchPage(browser.context, server.url, q.toString()));
    const page = Number(o['page-runs']) > 0 ? await pageTimings(browser.context, server.url, Number(o['page-runs'])) : null;
    const report = {
      chromium: browser.context.browser()?.version() ?? null,
      wasm_bytes: wasmBytes.length,
      wasm_gzip_bytes: gzipSync(wasmBytes, { level: 9 }).length,
      results: wasm.map((w) => {
        const nat = native.results.find((r) => r.op === w.op && r.samples === w.samples);
        return { ...w, native_median_s: nat?.median_s ?? null, ratio: nat && w.median_s ? w.median_s / nat.median_s : null };
      }),
      page,
    };
    print(report);
    if (o.out) writeFileSync(o.out, JSON.stringify(report, null, 2) + '\n');
  } finally {
    await browser.close();
    server.stop();
  }
}

function print(report) {
  console.log(`wasm (the first view's module): ${report.wasm_bytes} bytes, ${(report.wasm_gzip_bytes / 1024).toFixed(1)} KiB gzipped (target < 400 KiB)`);
  console.log('\noperation        samples      native        wasm   wasm/native  (target ≤ 1.5)');
  for (const r of report.results) {
    if (r.error) { console.log(`${r.op ?? ''} ${r.samples ?? ''}: ERROR ${r.error}`); continue; }
    const ratio = r.ratio == null ? '—' : r.ratio.toFixed(2) + (r.ratio <= 1.5 ? '  met' : '  missed');
    console.log(`${r.op.padEnd(16)} ${String(r.samples).padStart(8)} ${fmt(r.native_median_s).padStart(11)} ${fmt(r.median_s).padStart(11)}   ${ratio}`);
  }
  const p = report.page;
  if (!p) return;
  console.log(`\npage: interactive (body[data-ready]) ${p.ready_ms?.toFixed(0)} ms after navigation start (target < 1000 ms); load event ${p.load_ms?.toFixed(0)} ms`);
  console.log(`first run: "${p.first_run_status}"`);
  for (const [name, v] of Object.entries(p.presets)) console.log(`preset ${name.padEnd(18)} simulate + analyse + draw: median ${v.median_ms} ms (runs ${v.runs_ms.join(', ')})`);
  for (const [name, v] of Object.entries(p.paper)) console.log(`button ${name.padEnd(19)} computed and shown: first click ${v.first_click_ms} ms (worker start included), then median ${v.median_ms} ms (runs ${v.runs_ms.join(', ')})`);
  console.log(`Table 1 (all four ρ) button: ${p.paper.table1.first_click_ms} ms first, ${p.paper.table1.median_ms} ms after (target < 300 ms); experiment preset: ${p.presets.experiment.median_ms} ms (target < 500 ms)`);
}

await main();
