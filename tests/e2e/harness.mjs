// Shared set-up for the browser tests: a static server on a free loopback port, and
// Debian's Chromium driven by playwright-core (it never downloads a browser).
import { after, before } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, mkdirSync, readdirSync, rmSync, symlinkSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

export const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
export const ARTIFACTS = join(ROOT, 'tests', 'e2e', 'artifacts');
/** The page's module built with the test-only exports (`make wasm-test`). */
export const TEST_PKG = join(ROOT, 'target', 'e2e-pkg');

/**
 * Serves www/ (or the directory `site`) on 127.0.0.1 at a free port; resolves to { url, stop }.
 * With `pkg`, a directory holding another build of the page's module, the page gets that build
 * as pkg/ (www/ is served through a temporary directory of links). With `at`, a sub-path such
 * as 'course/gyro', the site is served there and nothing else is (`url` ends with it).
 */
export function serve({ pkg, site, at } = {}) {
  let root = site ?? join(ROOT, 'www');
  let links = null;
  if (at && pkg) return Promise.reject(new Error('serve: `at` serves a built site, which brings its own module, not `pkg`'));
  if (at) {
    links = mkdtempSync(join(tmpdir(), 'gyroarray-site-'));
    mkdirSync(dirname(join(links, at)), { recursive: true });
    symlinkSync(root, join(links, at));
    root = links;
  } else if (pkg) {
    if (!existsSync(join(pkg, 'gyroarray_web.js'))) {
      return Promise.reject(new Error(`${pkg} holds no build of the module (make wasm-test builds it)`));
    }
    links = mkdtempSync(join(tmpdir(), 'gyroarray-www-'));
    for (const name of readdirSync(root)) if (name !== 'pkg') symlinkSync(join(root, name), join(links, name));
    symlinkSync(pkg, join(links, 'pkg'));
    root = links;
  }
  const removeLinks = () => { if (links) rmSync(links, { recursive: true, force: true }); };
  return new Promise((resolve, reject) => {
    const proc = spawn('python3', ['-u', '-m', 'http.server', '0', '--bind', '127.0.0.1', '--directory', root],
      { stdio: ['ignore', 'pipe', 'pipe'] });
    const timer = setTimeout(() => reject(new Error('server did not start')), 10000);
    proc.stdout.on('data', (chunk) => {
      const m = /port (\d+)/.exec(chunk.toString());
      if (m) {
        clearTimeout(timer);
        resolve({ url: `http://127.0.0.1:${m[1]}/${at ? at + '/' : ''}`, stop: () => { proc.kill(); removeLinks(); } });
      }
    });
    proc.stderr.on('data', () => {});
    proc.on('error', (e) => { removeLinks(); reject(e); });
  });
}

/** Launches headless Chromium with a fresh profile; resolves to { browser, close }. */
export async function launch() {
  const profile = mkdtempSync(join(tmpdir(), 'gyroarray-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    acceptDownloads: true,
    viewport: { width: 1200, height: 900 },
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  return {
    context,
    close: async () => { await context.close(); rmSync(profile, { recursive: true, force: true }); },
  };
}

/**
 * Opens the page and records console errors, page errors and any request that leaves
 * the page's directory (its origin, when served at the root). Waits until the page says it is ready.
 */
export async function openPage(context, url) {
  const page = await context.newPage();
  const problems = [];
  const scope = new URL('.', url).href;
  page.on('console', (m) => { if (m.type() === 'error') problems.push('console: ' + m.text() + (m.location()?.url ? ' (' + m.location().url + ')' : '')); });
  page.on('pageerror', (e) => problems.push('pageerror: ' + e.message));
  page.on('request', (r) => {
    const u = r.url();
    if (!u.startsWith(scope) && !u.startsWith('blob:') && !u.startsWith('data:')) problems.push('request left the page: ' + u);
  });
  await page.goto(url);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  return { page, problems };
}

/** Waits until the chart `selector` is drawn, scrolled into view first: the page draws a chart
 * only once it is near the screen. */
export async function drawn(page, selector, { timeout = 30000 } = {}) {
  await page.locator(selector).scrollIntoViewIfNeeded({ timeout });
  await page.waitForSelector(`${selector}[data-drawn="true"]`, { timeout });
}

/** Waits until every shown chart that has a spec is drawn, scrolling to each in turn. */
export async function drawnAll(page, options) {
  const ids = await page.$$eval('canvas[data-chart]', (cs) => cs.filter((c) => c.checkVisibility()).map((c) => c.id));
  for (const id of ids) await drawn(page, `#${id}`, options);
}

/** Saves a screenshot of `locator` (or the page) under tests/e2e/artifacts/. */
export async function screenshot(target, name, { fullPage = true } = {}) {
  mkdirSync(ARTIFACTS, { recursive: true });
  const full = typeof target.goto === 'function' ? { fullPage } : {};
  await target.screenshot({ path: join(ARTIFACTS, name + '.png'), ...full });
}

/** Number of canvas pixels that are not plain white (a chart draws some). */
export function inkedPixels(page, selector) {
  return page.$eval(selector, (c) => {
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] < 240 || d[i + 1] < 240 || d[i + 2] < 240) n++;
    return n;
  });
}

/** The two sizes every screenshot of the page is taken at: a laptop and a phone. */
export const VIEWPORTS = [{ name: 'desktop', width: 1280, height: 800 }, { name: 'phone', width: 390, height: 844 }];

/**
 * Screenshots `selector` (or the first screen, for `null`) at each of VIEWPORTS as
 * NAME-desktop.png and NAME-phone.png, then restores the page's viewport.
 */
export async function shots(page, selector, name) {
  const before = page.viewportSize();
  for (const v of VIEWPORTS) {
    await page.setViewportSize({ width: v.width, height: v.height });
    // The page redraws its charts for the new width 150 ms after a resize.
    await page.waitForTimeout(400);
    await screenshot(selector ? page.locator(selector) : page, `${name}-${v.name}`, { fullPage: false });
  }
  if (before) await page.setViewportSize(before);
}

/**
 * One page for a whole test file: before its tests, the page is served, Chromium launched and
 * the page opened (then the chart `chart` awaited, if given, see `drawn`); after them, the page must have logged no
 * problem, and everything is closed. `ready(shared)` gets `{ page, server, browser }` once
 * open (a second before() hook of the file may run first, so it is not used).
 */
export function pageForFile({ chart, ready } = {}) {
  const s = {};
  before(async () => {
    s.server = await serve();
    s.browser = await launch();
    ({ page: s.page, problems: s.problems } = await openPage(s.browser.context, s.server.url));
    if (chart) await drawn(s.page, chart, { timeout: 60000 });
    ready?.(s);
  });
  after(async () => {
    assert.deepEqual(s.problems ?? [], []);
    await s.browser?.close();
    s.server?.stop();
  });
}
