// A panic inside the module is reported in the page and the next run works.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT, TEST_PKG, drawn, launch, openPage, serve } from './harness.mjs';

// `server` serves the page's own module; `testServer` the build with panicForTests.
let server, testServer, browser;
before(async () => { server = await serve(); testServer = await serve({ pkg: TEST_PKG }); browser = await launch(); });
after(async () => { await browser?.close(); server?.stop(); testServer?.stop(); });

test('a panic in the worker is reported and the next run works', async () => {
  const { page, problems } = await openPage(browser.context, testServer.url);
  await drawn(page, '#fig9', { timeout: 30000 });
  const message = await page.evaluate(async () => {
    const { run } = await import('./js/compute.js');
    try { await run({ kind: 'panic' }); return 'no error'; } catch (e) { return e.message; }
  });
  assert.match(message, /internal error in the module/);
  // The panic hook logs the panic to the console: that is the report, and the only one.
  assert.equal(problems.length, 1, problems.join('\n'));
  assert.match(problems[0], /deliberate panic/);
  await page.fill('#f-seed', '7');
  await page.click('#simulate');
  await page.waitForFunction(() => /Simulated 8 gyros/.test(document.querySelector('#sim-status').textContent) && /seed=7/.test(location.search));
  assert.equal(problems.length, 1);
  await page.close();
});

test('the page\'s own module has neither the test nor the bench exports, and refuses a panic job', async () => {
  const glue = readFileSync(join(ROOT, 'www', 'pkg', 'gyroarray_web.js'), 'utf8');
  for (const name of ['panicForTests', 'benchOp', 'benchOps', 'benchRelease']) {
    assert.doesNotMatch(glue, new RegExp(`\\b${name}\\b`), name);
  }
  const { page, problems } = await openPage(browser.context, server.url);
  await drawn(page, '#fig9', { timeout: 30000 });
  const message = await page.evaluate(async () => {
    const { run } = await import('./js/compute.js');
    try { await run({ kind: 'panic' }); return 'no error'; } catch (e) { return e.message; }
  });
  assert.equal(message, "unknown job 'panic'");
  await page.fill('#f-seed', '7');
  await page.click('#simulate');
  await page.waitForFunction(() => /Simulated 8 gyros/.test(document.querySelector('#sim-status').textContent) && /seed=7/.test(location.search));
  assert.deepEqual(problems, []);
  await page.close();
});

test('the Content-Security-Policy allows only the page\'s own scripts', async () => {
  const { page } = await openPage(browser.context, server.url);
  const csp = await page.getAttribute('meta[http-equiv="Content-Security-Policy"]', 'content');
  assert.match(csp, /script-src 'self' 'wasm-unsafe-eval'/);
  assert.match(csp, /connect-src 'self'/);
  assert.match(csp, /object-src 'none'/);
  // An inline script injected now is refused by the policy.
  const ran = await page.evaluate(() => new Promise((resolve) => {
    window.__inline = false;
    const s = document.createElement('script');
    s.textContent = 'window.__inline = true';
    document.body.append(s);
    setTimeout(() => resolve(window.__inline), 100);
  }));
  assert.equal(ran, false);
  await page.close();
});

test('cancel stops a long run and the page stays usable', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await drawn(page, '#fig9', { timeout: 30000 });
  const before = await page.textContent('table[data-result="noise-terms"]');
  await page.fill('#f-rate', '200');
  await page.fill('#f-duration', '7200');
  await page.click('#simulate');
  await page.waitForSelector('#cancel:not([hidden])');
  assert.equal(await page.isVisible('#progress'), true);
  // The page stays interactive while the worker computes.
  const t0 = Date.now();
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => r())));
  assert.ok(Date.now() - t0 < 1000, 'the main thread answered');
  await page.click('#cancel');
  await page.waitForFunction(() => document.querySelector('#sim-status').textContent === 'Cancelled.');
  assert.equal(await page.isHidden('#cancel'), true);
  assert.equal(await page.textContent('table[data-result="noise-terms"]'), before);
  await page.fill('#f-rate', '10');
  await page.fill('#f-duration', '600');
  await page.click('#simulate');
  await page.waitForFunction(() => /Simulated 8 gyros × 6,000 samples/.test(document.querySelector('#sim-status').textContent));
  assert.deepEqual(problems, []);
  await page.close();
});
