// The main thread's work while a built site loads, less noisy than Lighthouse's blocking time on
// a loaded machine: Chromium (Lighthouse's phone screen, 412 × 823, unthrottled) opens DIST and
// waits SECONDS; prints the charts drawn, the long tasks (PerformanceObserver) and the time the
// CDP sampling profiler saw in drawChart, in plotters' text measuring (offsetHeight) and in the
// exercises' answers. A benchmark, not a test.
//
//   node tests/bench/lighthouse/profile.mjs [DIST (dist)] [SECONDS (30)]
import { chromium } from '../../e2e/node_modules/playwright-core/index.mjs';
import { serveSite } from './serve.mjs';

const [dist = 'dist', seconds = '30'] = process.argv.slice(2);
const site = await serveSite(dist);
const browser = await chromium.launch({ executablePath: process.env.CHROME_PATH ?? '/usr/bin/chromium', args: ['--no-sandbox'] });
try {
  const context = await browser.newContext({ viewport: { width: 412, height: 823 }, deviceScaleFactor: 1.75, isMobile: true, hasTouch: true });
  const page = await context.newPage();
  await page.addInitScript(() => {
    window.longTasks = [];
    new PerformanceObserver((l) => { for (const e of l.getEntries()) window.longTasks.push(e.duration); })
      .observe({ type: 'longtask', buffered: true });
  });
  const cdp = await context.newCDPSession(page);
  await cdp.send('Profiler.enable');
  await cdp.send('Profiler.setSamplingInterval', { interval: 200 });
  await cdp.send('Profiler.start');
  await page.goto(site.url);
  await page.waitForTimeout(Number(seconds) * 1000);
  const { profile } = await cdp.send('Profiler.stop');
  const tasks = await page.evaluate(() => window.longTasks);
  const drawn = await page.$$eval('canvas[data-drawn="true"]', (cs) => cs.map((c) => c.id));
  console.log(`${drawn.length} charts drawn in ${seconds} s: ${drawn.join(' ')}`);
  const ms = (x) => Math.round(x);
  console.log(`${tasks.length} long tasks, ${ms(tasks.reduce((s, d) => s + d, 0))} ms, ` +
    `blocking (each beyond 50 ms) ${ms(tasks.reduce((s, d) => s + Math.max(0, d - 50), 0))} ms`);
  // Time of each sample, given to every function on its stack once.
  const nodes = new Map(profile.nodes.map((n) => [n.id, n]));
  const parent = new Map();
  for (const n of profile.nodes) for (const c of n.children ?? []) parent.set(c, n.id);
  const inclusive = new Map();
  profile.samples.forEach((id, i) => {
    const names = new Set();
    for (let x = id; x !== undefined; x = parent.get(x)) names.add(nodes.get(x).callFrame.functionName);
    for (const f of names) inclusive.set(f, (inclusive.get(f) ?? 0) + (profile.timeDeltas[i + 1] ?? 0) / 1000);
  });
  const offsetHeight = [...inclusive].filter(([f]) => /offsetHeight/.test(f)).reduce((s, [, t]) => s + t, 0);
  console.log(`profiled: drawChart ${ms(inclusive.get('drawChart') ?? 0)} ms, text measuring (offsetHeight) ` +
    `${ms(offsetHeight)} ms, exerciseAnswer ${ms(inclusive.get('exerciseAnswer') ?? 0)} ms`);
} finally {
  await browser.close();
  await site.close();
}
