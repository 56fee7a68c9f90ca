// `make lighthouse`: Lighthouse (this directory's pinned 12.2.3) in its default mobile mode
// (simulated Slow 4G, 4× CPU slowdown, a Moto G Power–sized screen) against the built site,
// served by serve.mjs with its .br/.gz copies. Prints the four category scores, LCP, TBT, CLS
// and each audit that keeps a category below 100; writes the reports to OUT (.json, .html).
// A benchmark, not a test: nothing here fails on a score.
//
//   node tests/bench/lighthouse/run.mjs [DIST (dist)] [OUT (target/lighthouse/report)]
//   CHROME_PATH (default /usr/bin/chromium) names the browser.
import { spawn } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { serveSite } from './serve.mjs';

const HERE = dirname(fileURLToPath(import.meta.url));
const [dist = 'dist', out = 'target/lighthouse/report'] = process.argv.slice(2);
if (!existsSync(join(dist, 'index.html'))) throw new Error(`${dist} holds no site (make dist builds it)`);
const lighthouse = join(HERE, 'node_modules', '.bin', 'lighthouse');
if (!existsSync(lighthouse)) throw new Error(`no Lighthouse in ${HERE} (make lighthouse installs it)`);
mkdirSync(dirname(resolve(out)), { recursive: true });

// The server runs in this process, so Lighthouse runs beside it, not blocking it.
const site = await serveSite(dist);
try {
  const args = [site.url, '--quiet', '--output=json', '--output=html', `--output-path=${out}`,
    '--chrome-flags=--headless=new --no-sandbox'];
  const env = { ...process.env, CHROME_PATH: process.env.CHROME_PATH ?? '/usr/bin/chromium' };
  const code = await new Promise((done, fail) => spawn(lighthouse, args, { stdio: 'inherit', env }).on('exit', done).on('error', fail));
  if (code !== 0) throw new Error(`lighthouse exited with ${code}`);
} finally {
  await site.close();
}

const report = JSON.parse(readFileSync(`${out}.report.json`, 'utf8'));
const s = report.configSettings;
console.log(`Lighthouse ${report.lighthouseVersion}, ${s.formFactor}, throttling ${s.throttlingMethod}: ` +
  `RTT ${s.throttling.rttMs} ms, ${(s.throttling.throughputKbps / 1000).toFixed(1)} Mbit/s, CPU ×${s.throttling.cpuSlowdownMultiplier}; ` +
  `${report.environment.hostUserAgent.match(/Chrome\/[\d.]+/)?.[0] ?? ''}`);
for (const c of Object.values(report.categories)) console.log(`${c.title.padEnd(16)} ${Math.round(c.score * 100)}`);
const a = report.audits;
console.log(`LCP ${a['largest-contentful-paint'].displayValue}, TBT ${a['total-blocking-time'].displayValue}, ` +
  `CLS ${a['cumulative-layout-shift'].displayValue}, FCP ${a['first-contentful-paint'].displayValue}, ` +
  `Speed Index ${a['speed-index'].displayValue}; transferred ${a['total-byte-weight'].displayValue}`);
for (const c of Object.values(report.categories)) {
  const failing = c.auditRefs.filter((r) => r.weight > 0 && a[r.id].score !== null && a[r.id].score < 1);
  for (const r of failing) console.log(`  ${c.title}: ${r.id} (${a[r.id].score}) ${a[r.id].displayValue ?? ''}`);
}
console.log(`reports: ${out}.report.html, ${out}.report.json`);
