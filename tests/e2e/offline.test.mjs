// The built site offline after one visit, in Chromium: the service worker (www/sw.js, filled
// by web/dist.mjs) caches every file, so with the network off a reload shows the page, runs a
// preset, opens an exercise from a teacher's link and reads a dropped log. A new deploy is
// announced and, once accepted, replaces the old one whole: a page gets the files of one
// version only. The page is installable (its manifest and icons), and on the dev server the
// unbuilt worker leaves every request to the network.
import { after, test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { appendFileSync, cpSync, existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { HASH_LENGTH, WORKER, siteFiles } from '../../web/dist.mjs';
import { ROOT, drawn, inkedPixels, launch, openPage, screenshot, serve } from './harness.mjs';

const DIST = join(ROOT, 'dist');
const AT = 'course/gyro';
const SAMPLE = join(ROOT, 'www', 'data', 'px4-sensor-combined-gyro.csv');
const AXE = readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');

const opened = [];
after(async () => {
  for (const { browser, server } of opened) { await browser.close(); server.stop(); }
});

/** A browser on a fresh profile and a server of `site` at /course/gyro/ (or of www/, for null). */
async function start(site) {
  if (site && !existsSync(join(site, 'index.html'))) throw new Error(`${site} holds no site (make dist builds it)`);
  const server = await serve(site ? { site, at: AT } : {});
  const browser = await launch();
  opened.push({ browser, server });
  return { server, browser };
}

/** Waits until an activated service worker controls `page`; resolves to its script's URL. */
async function controlled(page) {
  await page.waitForFunction(() => navigator.serviceWorker.controller?.state === 'activated', null, { timeout: 60000 });
  return page.evaluate(() => navigator.serviceWorker.controller.scriptURL);
}

/**
 * Waits until `page` is controlled and has fetched what it prefetches when idle (the log
 * readers' module): a deploy that replaces the host's files under a fetch in flight would
 * fail it, which is the test's doing, not the page's.
 */
async function settled(page) {
  await controlled(page);
  await page.waitForFunction(() => performance.getEntriesByType('resource')
    .filter((e) => e.name.includes('/pkg/gyroarray_web_logs')).length >= 2, null, { timeout: 60000 });
}

/** The path, relative to the site's root `base`, of a URL under it (index.html for the root). */
const sitePath = (url, base) => {
  const path = new URL(url).pathname.slice(new URL(base).pathname.length);
  return path === '' ? 'index.html' : path;
};

/**
 * Records what the pages and their workers get of the site at `base` (not the service
 * worker's own fetches); `take()` returns { responses: [{ path, status, fromServiceWorker,
 * body }], failed: [text] } since the last take.
 */
function record(context, base) {
  let responses = [];
  let failed = [];
  const bodies = [];
  context.on('response', (r) => {
    if (r.request().serviceWorker() || !r.url().startsWith(base)) return;
    const entry = { path: sitePath(r.url(), base), status: r.status(), fromServiceWorker: r.fromServiceWorker(), body: null };
    responses.push(entry);
    bodies.push(r.body().then((b) => { entry.body = b; }, () => {}));
  });
  context.on('requestfailed', (r) => { if (!r.serviceWorker()) failed.push(`${r.url()}: ${r.failure()?.errorText}`); });
  return {
    take: async () => {
      await Promise.all(bodies.splice(0));
      const got = { responses, failed };
      responses = [];
      failed = [];
      return got;
    },
  };
}

/** The hash a hashed name carries, or null for index.html and the worker. */
const nameHash = (path) => new RegExp(`\\.([0-9a-f]{${HASH_LENGTH}})\\.[^./]+$`).exec(path)?.[1] ?? null;
const sha256 = (bytes) => createHash('sha256').update(bytes).digest('hex');

test('with the network off, a reload shows the page, runs a preset, opens a teacher\'s link and reads a dropped log', { timeout: 240000 }, async () => {
  const { server, browser } = await start(DIST);
  const { context } = browser;
  const { page, problems } = await openPage(context, server.url);
  await drawn(page, '#fig5a', { timeout: 60000 });
  assert.equal(await controlled(page), server.url + WORKER);
  // A teacher's link, made while online: five gyros, a seed of the teacher's.
  await page.fill('#f-gyros', '5');
  await page.fill('#f-seed', '424242');
  await page.click('[data-exercise="rf-sqrt-n"] .ex-teacher');
  const link = await page.getAttribute('[data-exercise="rf-sqrt-n"] .ex-link a', 'href');
  assert.ok(link.startsWith(server.url) && link.endsWith('#ex=rf-sqrt-n'), link);

  // The network goes: the browser is offline and the server stops.
  await context.setOffline(true);
  server.stop();
  assert.equal(await page.evaluate(() => fetch('not-in-the-site.txt').then(() => 'answered', () => 'no network')), 'no network');
  assert.deepEqual(problems.splice(0), [`console: Failed to load resource: net::ERR_INTERNET_DISCONNECTED (${server.url}not-in-the-site.txt)`], 'only the probe failed');
  const recorder = record(context, server.url);
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  await drawn(page, '#fig5a', { timeout: 60000 });

  // A preset of the paper, computed in a worker and drawn.
  await page.click('[data-preset="fig2"]');
  await page.waitForFunction(() => /computed in|failed/.test(document.querySelector('#paper-status').textContent), null, { timeout: 60000 });
  assert.doesNotMatch(await page.textContent('#paper-status'), /failed/);
  await drawn(page, '#fig2');
  assert.ok(await inkedPixels(page, '#fig2') > 5000, 'Figure 2 is drawn');

  // The teacher's link opens its exercise with its settings.
  await page.goto(link);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  assert.equal(await page.inputValue('#f-gyros'), '5');
  assert.equal(await page.inputValue('#f-seed'), '424242');
  assert.equal(await page.evaluate(() => document.querySelector('.exercise.current')?.dataset.exercise), 'rf-sqrt-n');
  assert.match(await page.textContent('[data-exercise="rf-sqrt-n"] .ex-question'), /5 gyros/);

  // A log dropped on section 2 is read (in a worker) and analysed.
  const dropped = await page.evaluateHandle((text) => {
    const dt = new DataTransfer();
    dt.items.add(new File([text], 'px4-gyro.csv', { type: 'text/csv' }));
    return dt;
  }, readFileSync(SAMPLE, 'utf8'));
  await page.dispatchEvent('#drop', 'drop', { dataTransfer: dropped });
  await page.waitForFunction(() => /Read 3 channels/.test(document.querySelector('#data-status').textContent), null, { timeout: 60000 });
  await screenshot(page, 'offline-dropped-log', { fullPage: false });

  // Everything came from the worker's cache, and nothing asked of the network failed.
  const got = await recorder.take();
  assert.deepEqual(got.failed, []);
  const site = siteFiles(DIST);
  assert.ok(got.responses.some((r) => r.path.endsWith('.wasm')), 'the module was loaded');
  for (const r of got.responses) {
    assert.ok(r.fromServiceWorker, `${r.path} did not come from the service worker`);
    assert.ok(site.includes(r.path), `${r.path} is not a file of the site`);
  }
  assert.deepEqual(problems, []);
});

/** Each cache of the page's origin: { name: [URL of each entry] }. */
const cacheContents = (page) => page.evaluate(async () => Object.fromEntries(await Promise.all((await caches.keys())
  .map(async (name) => [name, (await (await caches.open(name)).keys()).map((r) => r.url).sort()]))));

/**
 * Clicks the update banner's Reload and resolves once the page has reloaded and is ready.
 * Call it after `settled(page)`: the new worker deletes the old files' cache, so a later
 * prefetch would ask the host for them.
 */
async function acceptUpdate(page) {
  assert.equal(await page.getAttribute('.update-banner', 'role'), 'status');
  await page.evaluate(() => { window.beforeTheUpdate = true; });
  await page.click('.update-banner button:not(.later)');
  await page.waitForFunction(() => !window.beforeTheUpdate && document.body.dataset.ready === 'true', null, { timeout: 60000 });
}

/** Builds the site from a copy of www/ changed by `change(dir)` into `out`; returns its files. */
function buildChanged(tmp, out, change) {
  const src = join(tmp, 'www-changed');
  cpSync(join(ROOT, 'www'), src, { recursive: true, filter: (f) => !/\/bench[^/]*$/.test(f) });
  change(src);
  const r = spawnSync(process.execPath, [join(ROOT, 'web', 'dist.mjs'), src, out], { encoding: 'utf8' });
  assert.equal(r.status, 0, r.stderr);
  rmSync(src, { recursive: true });
  return siteFiles(out);
}

/** Replaces what the host serves from `host` by the site in `site`. */
function deploy(site, host) {
  rmSync(host, { recursive: true, force: true });
  cpSync(site, host, { recursive: true });
}

test('a new deploy: the page says a new version is ready, and once accepted every file it gets is the new one\'s', { timeout: 300000 }, async () => {
  const tmp = mkdtempSync(join(tmpdir(), 'gyroarray-deploys-'));
  try {
    // Deploy B: a real second build, of www/ with one module changed (so the modules that
    // import it, up to main.js, change names too, and the worker's version).
    const b = join(tmp, 'b');
    const siteB = buildChanged(tmp, b, (src) => appendFileSync(join(src, 'js', 'state.js'), '\n// deploy B\n'));
    const siteA = siteFiles(DIST);
    const onlyA = siteA.filter((f) => !siteB.includes(f));
    const onlyB = siteB.filter((f) => !siteA.includes(f));
    for (const f of ['js/state.', 'js/main.']) assert.ok(onlyB.some((g) => g.startsWith(f)), `B has a new ${f}*.js`);

    // A visit to deploy A, then the host serves deploy B alone.
    const host = join(tmp, 'host');
    deploy(DIST, host);
    const { server, browser } = await start(host);
    const { page, problems } = await openPage(browser.context, server.url);
    await drawn(page, '#fig5a', { timeout: 60000 });
    await settled(page);
    assert.equal(await page.$('.update-banner button'), null, 'no banner for the first version');
    deploy(b, host);
    const recorder = record(browser.context, server.url);
    await page.reload();
    await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });

    // The reloaded page is deployment A's, from A's cache, and says B is ready; so is the
    // next one, while B waits with its files cached beside A's.
    await page.waitForSelector('.update-banner button', { timeout: 60000 });
    assert.match(await page.textContent('.update-banner'), /^A new version of this page is ready\./);
    await drawn(page, '#fig5a', { timeout: 60000 });
    assert.equal(Object.keys(await cacheContents(page)).length, 2, 'A\'s and B\'s caches');
    await page.reload();
    await page.waitForSelector('.update-banner button', { timeout: 60000 });
    await drawn(page, '#fig5a', { timeout: 60000 });
    await screenshot(page, 'offline-new-version', { fullPage: false });
    await page.evaluate(AXE);
    assert.deepEqual(await page.evaluate(async () => (await window.axe.run(document.querySelector('.update-banner'), { resultTypes: ['violations'] }))
      .violations.map((v) => `${v.id}: ${v.nodes.map((n) => n.target.join(' ')).join(', ')}`)), [], 'axe on the banner');
    await settled(page); // its prefetch belongs before accepting
    const beforeAccepting = await recorder.take();
    for (const r of beforeAccepting.responses) {
      assert.ok(r.fromServiceWorker && siteA.includes(r.path), `${r.path}: not deploy A's, from its cache, before accepting B`);
    }
    assert.ok(beforeAccepting.responses.filter((r) => r.path === 'index.html').length === 2, 'two reloads');
    assert.ok(beforeAccepting.responses.some((r) => onlyA.includes(r.path)));

    await acceptUpdate(page);
    await drawn(page, '#fig5a', { timeout: 60000 });
    // A file fetched when first used: the sample log.
    await page.click('[data-exercise="real-log"] .ex-sample');
    await page.waitForFunction(() => /Read 3 channels/.test(document.querySelector('#data-status').textContent), null, { timeout: 60000 });

    // Every file the page and its workers got is B's, by name and by content, from B's cache.
    const after = await recorder.take();
    assert.deepEqual(after.failed, []);
    const indexB = sha256(readFileSync(join(b, 'index.html')));
    for (const r of after.responses) {
      assert.ok(siteB.includes(r.path) && !onlyA.includes(r.path), `${r.path} is not deploy B's`);
      assert.ok(r.fromServiceWorker, `${r.path} did not come from the service worker`);
      assert.ok(r.body, `${r.path}: no body`);
      const hash = nameHash(r.path);
      if (hash) assert.equal(sha256(r.body).slice(0, HASH_LENGTH), hash, `${r.path}: content of another file`);
      else assert.equal(sha256(r.body), indexB, `${r.path} is not B's`);
    }
    for (const f of onlyB.filter((f) => /^js\/(main|state)\./.test(f))) assert.ok(after.responses.some((r) => r.path === f), `B's ${f} was not loaded`);
    // One cache is left, holding B's files.
    const caches = await cacheContents(page);
    assert.deepEqual(Object.values(caches), [siteB.filter((f) => f !== WORKER).map((f) => server.url + f).sort()]);
    assert.deepEqual(problems, []);
  } finally {
    rmSync(tmp, { recursive: true, force: true });
  }
});

test('on the dev server, the unbuilt worker replaces a built site\'s once accepted, deletes its cache and leaves every request to the network', { timeout: 240000 }, async () => {
  const tmp = mkdtempSync(join(tmpdir(), 'gyroarray-dev-'));
  try {
    const host = join(tmp, 'host');
    deploy(DIST, host);
    const { server, browser } = await start(host);
    const { page, problems } = await openPage(browser.context, server.url);
    await drawn(page, '#fig5a', { timeout: 60000 });
    await settled(page);
    assert.equal(Object.keys(await cacheContents(page)).length, 1, 'the built site is cached');
    // The same address now serves www/ as it is, as `make serve` does.
    deploy(join(ROOT, 'www'), host);
    await page.reload();
    await page.waitForSelector('.update-banner button', { timeout: 60000 });
    // "Not now" puts it off until the next load.
    await page.click('.update-banner button.later');
    assert.equal(await page.$eval('.update-banner', (b) => b.childElementCount), 0);
    await page.reload();
    await page.waitForSelector('.update-banner button', { timeout: 60000 });
    await settled(page); // the built page's prefetch, from its worker, is not recorded
    const recorder = record(browser.context, server.url);
    await acceptUpdate(page);
    await drawn(page, '#fig5a', { timeout: 60000 });
    assert.equal(await page.evaluate(() => navigator.serviceWorker.controller?.scriptURL), server.url + WORKER);
    const got = await recorder.take();
    assert.ok(got.responses.some((r) => r.path === 'js/main.js'), 'the page is www/\'s');
    for (const r of got.responses) assert.ok(!r.fromServiceWorker, `${r.path} came from the service worker`);
    assert.deepEqual(await cacheContents(page), {});
    assert.deepEqual(problems, []);
  } finally {
    rmSync(tmp, { recursive: true, force: true });
  }
});

/** A PNG's width × height, from its IHDR chunk. */
function pngSize(bytes) {
  assert.ok(bytes.subarray(1, 4).toString('latin1') === 'PNG' && bytes.subarray(12, 16).toString('latin1') === 'IHDR', 'a PNG');
  return `${bytes.readUInt32BE(16)}x${bytes.readUInt32BE(20)}`;
}

const rgb = (css) => css.match(/\d+/g).slice(0, 3).map(Number);

test('installable on a tablet: Chromium reads the manifest, finds no installability error, and the icons are their sizes', async () => {
  const { server, browser } = await start(DIST);
  const { page, problems } = await openPage(browser.context, server.url);
  const cdp = await browser.context.newCDPSession(page);
  const { errors, manifest } = await cdp.send('Page.getAppManifest');
  assert.deepEqual(errors, []);
  assert.deepEqual((await cdp.send('Page.getInstallabilityErrors')).installabilityErrors, []);
  // The app opens the site's root, wherever it is hosted, and keeps to it.
  assert.equal(manifest.startUrl, server.url);
  assert.equal(manifest.scope, server.url);
  assert.equal(manifest.display, 'kStandalone');
  assert.deepEqual(rgb(manifest.themeColor), rgb(await page.$eval('header h1', (h) => getComputedStyle(h).color)), 'the page\'s accent');
  const sizes = [];
  for (const icon of manifest.icons.filter((i) => i.type === 'image/png')) {
    assert.equal(pngSize(readFileSync(join(DIST, sitePath(icon.url, server.url)))), icon.sizes, icon.url);
    sizes.push(icon.sizes);
  }
  for (const size of ['192x192', '512x512']) assert.ok(sizes.includes(size), `a ${size} PNG icon`);
  assert.ok(manifest.icons.some((i) => i.type === 'image/svg+xml'), 'the SVG icon');
  assert.deepEqual(problems, []);
});
