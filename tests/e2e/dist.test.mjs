// The published site: `make dist`'s dist/, served under a sub-path by a plain static server,
// loads, simulates and draws fetching only its own files; every file but index.html and the
// service worker is named by its content's hash, the worker lists the others, the compressed
// copies hold the files, and what the page does not load (the bench page, source maps, the
// test build's exports) is not there. A build from a source that lacks a file stops with a
// message that names it. (tests/e2e/offline.test.mjs tests the service worker in the browser.)
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, mkdtempSync, readdirSync, readFileSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { extname, join, relative } from 'node:path';
import { brotliDecompressSync, gunzipSync } from 'node:zlib';
import { BUILD_LINE, COMPRESSIBLE, COPIES, HASH_LENGTH, WORKER, siteFiles } from '../../web/dist.mjs';
import { ROOT, drawn, inkedPixels, launch, openPage, screenshot, serve } from './harness.mjs';

const DIST = join(ROOT, 'dist');
const AT = 'course/gyro';
const UNHASHED = ['index.html', WORKER];

/** dist/'s files as paths relative to it: the site's files and their compressed copies. */
function files() {
  if (!existsSync(join(DIST, 'index.html'))) throw new Error(`${DIST} holds no site (make dist builds it)`);
  const all = readdirSync(DIST, { recursive: true, withFileTypes: true })
    .filter((d) => d.isFile()).map((d) => relative(DIST, join(d.parentPath ?? d.path, d.name)));
  const isCopy = (f) => COPIES.includes(extname(f));
  return { site: all.filter((f) => !isCopy(f)), copies: all.filter(isCopy) };
}

/** The BUILD the build wrote into a site's service worker. */
function workerBuild(dir) {
  const m = /^const BUILD = (\{.*\});$/m.exec(readFileSync(join(dir, WORKER), 'utf8'));
  assert.ok(m, `${dir}/${WORKER} has no BUILD filled in`);
  return JSON.parse(m[1]);
}

const HASHED = new RegExp(`^(.+)\\.([0-9a-f]{${HASH_LENGTH}})(\\.[^.]+)$`);
/** `js/main.0123456789.js` → `js/main.js`. */
const unhashed = (f) => f.replace(HASHED, '$1$3');

test('every file but index.html and the service worker is named by the SHA-256 of its content', () => {
  const { site } = files();
  for (const f of UNHASHED) assert.ok(site.includes(f), `${f} is not in dist/`);
  for (const f of site.filter((f) => !UNHASHED.includes(f))) {
    const m = HASHED.exec(f);
    assert.ok(m, `${f} has no hash in its name`);
    const hash = createHash('sha256').update(readFileSync(join(DIST, f))).digest('hex').slice(0, HASH_LENGTH);
    assert.equal(m[2], hash, `${f}: the name's hash is not its content's`);
  }
});

test('the service worker lists every other file of the site, and index.html by its SHA-256', () => {
  const build = workerBuild(DIST);
  assert.deepEqual([...build.files].sort(), siteFiles(DIST).filter((f) => f !== WORKER).sort());
  assert.equal(build.index, createHash('sha256').update(readFileSync(join(DIST, 'index.html'))).digest('hex'));
  assert.match(build.version, new RegExp(`^[0-9a-f]{${HASH_LENGTH}}$`));
  assert.ok(!readFileSync(join(DIST, WORKER), 'utf8').includes(BUILD_LINE), 'the unbuilt line is left');
});

test('each text and wasm file has .gz and .br copies that decompress to it', () => {
  const { site, copies } = files();
  const compressible = site.filter((f) => COMPRESSIBLE.includes(extname(f)));
  assert.ok(compressible.some((f) => f.endsWith('.wasm')), 'the wasm is compressed');
  const unpack = { '.gz': gunzipSync, '.br': brotliDecompressSync };
  for (const f of compressible) {
    const bytes = readFileSync(join(DIST, f));
    for (const ext of COPIES) {
      assert.ok(copies.includes(f + ext), `${f} has no ${ext} copy`);
      assert.ok(unpack[ext](readFileSync(join(DIST, f + ext))).equals(bytes), `${f}${ext} does not decompress to ${f}`);
    }
  }
  for (const c of copies) assert.ok(compressible.includes(c.slice(0, -extname(c).length)), `${c} is a copy of no file`);
});

test('nothing the page does not load: no bench page, no source map, no test-only export', () => {
  const { site } = files();
  const names = site.map(unhashed);
  for (const absent of ['bench.html', 'js/bench.js', 'data/README.md']) assert.ok(!names.includes(absent), `${absent} is in dist/`);
  for (const f of site) {
    assert.notEqual(extname(f), '.map', `${f} is a source map`);
    if (/\.(js|css)$/.test(f)) assert.doesNotMatch(readFileSync(join(DIST, f), 'utf8'), /sourceMappingURL/, f);
  }
  const glue = site.find((f) => unhashed(f) === 'pkg/gyroarray_web.js');
  assert.ok(glue, 'the module\'s glue is in dist/');
  assert.doesNotMatch(readFileSync(join(DIST, glue), 'utf8'), /export function panicForTests/, 'the glue is the test build\'s');
});

test('the first view\'s module holds no log reader; the log readers\' module does', () => {
  const { site } = files();
  const glue = (name) => readFileSync(join(DIST, site.find((f) => unhashed(f) === `pkg/${name}.js`)), 'utf8');
  for (const reader of ['analyseFile', 'analyseData', 'exerciseLogAnswer']) {
    assert.doesNotMatch(glue('gyroarray_web'), new RegExp(`export function ${reader}\\b`), `the first view's module exports ${reader}`);
    assert.match(glue('gyroarray_web_logs'), new RegExp(`export function ${reader}\\b`), `the log readers' module lacks ${reader}`);
  }
});

/**
 * Runs web/dist.mjs on a copy of www/ (links to its files) without the paths `without` and
 * with the files of `change` (path → text), into OUT, which holds a file from an earlier
 * build; resolves to { status, stderr, kept }: kept tells that file is still there.
 */
function buildFrom({ without = [], change = {} }) {
  const tmp = mkdtempSync(join(tmpdir(), 'gyroarray-dist-src-'));
  const mirror = (from, to, rel) => {
    mkdirSync(to, { recursive: true });
    for (const d of readdirSync(from, { withFileTypes: true })) {
      const path = rel ? `${rel}/${d.name}` : d.name;
      if (without.includes(path) || path in change) continue;
      if (d.isDirectory()) mirror(join(from, d.name), join(to, d.name), path); else symlinkSync(join(from, d.name), join(to, d.name));
    }
  };
  try {
    const src = join(tmp, 'www');
    mirror(join(ROOT, 'www'), src, '');
    for (const [path, text] of Object.entries(change)) writeFileSync(join(src, path), text);
    const out = join(tmp, 'dist');
    mkdirSync(out);
    writeFileSync(join(out, 'index.html'), 'an earlier build');
    const r = spawnSync(process.execPath, [join(ROOT, 'web', 'dist.mjs'), src, out], { encoding: 'utf8' });
    const kept = existsSync(join(out, 'index.html')) && readFileSync(join(out, 'index.html'), 'utf8') === 'an earlier build';
    return { status: r.status, stderr: r.stderr.replaceAll(tmp, 'TMP'), kept };
  } finally {
    rmSync(tmp, { recursive: true, force: true });
  }
}

test('a source without the module, a module, the service worker or its BUILD line: dist stops and says what is missing', () => {
  const cases = [
    [{ without: ['pkg'] }, /^dist: TMP\/www\/pkg\/gyroarray_web\.js, referenced by TMP\/www\/js\/\S+\.js, is missing \(`make wasm` builds pkg\/\)\n$/],
    [{ without: ['js/render.js'] }, /^dist: TMP\/www\/js\/render\.js, referenced by TMP\/www\/js\/\S+\.js, is missing\n$/],
    [{ without: [WORKER] }, /^dist: TMP\/www\/sw\.js, the service worker TMP\/www\/js\/\S+\.js registers, is missing\n$/],
    [{ change: { [WORKER]: readFileSync(join(ROOT, 'www', WORKER), 'utf8').replace(BUILD_LINE, 'const BUILD = {};') } },
      /^dist: TMP\/www\/sw\.js must hold the line `const BUILD = null;` once: the build writes the site's files there\n$/],
  ];
  for (const [source, message] of cases) {
    const r = buildFrom(source);
    assert.equal(r.status, 1, JSON.stringify(source));
    assert.match(r.stderr, message);
    assert.ok(r.kept, `${JSON.stringify(source)}: the failed build replaced the earlier one`);
  }
});

let server, browser;
before(async () => {
  files(); // fails at once, with what to run, when dist/ is not built
  server = await serve({ site: DIST, at: AT });
  browser = await launch();
});
after(async () => { await browser?.close(); server?.stop(); });

test(`under /${AT}/, the page runs the default simulation and loads the sample log, fetching only its own files`, async () => {
  const requested = new Set();
  const failed = [];
  browser.context.on('request', (r) => requested.add(r.url()));
  browser.context.on('requestfailed', (r) => failed.push(`${r.url()}: ${r.failure()?.errorText}`));
  browser.context.on('response', (r) => { if (r.status() >= 400) failed.push(`${r.url()}: HTTP ${r.status()}`); });
  assert.match(server.url, new RegExp(`/${AT}/$`));
  // openPage records console errors and any request outside the page's directory, /course/gyro/.
  const { page, problems } = await openPage(browser.context, server.url);
  await drawn(page, '#fig5a', { timeout: 30000 });
  assert.match(await page.textContent('#sim-status'), /Simulated 8 gyros × 36,000 samples/);
  const inked = await inkedPixels(page, '#fig5a');
  assert.ok(inked > 5000, `only ${inked} non-white pixels on the canvas`);
  // The sample log is fetched by a path in a module (rewritten to its hashed name).
  await page.click('[data-exercise="real-log"] .ex-sample');
  await page.waitForFunction(() => /Read 3 channels/.test(document.querySelector('#data-status').textContent), null, { timeout: 60000 });
  await screenshot(page, 'dist-default', { fullPage: false });

  assert.deepEqual(problems, []);
  assert.deepEqual(failed, []);
  const paths = [...requested].filter((u) => u.startsWith(server.url)).map((u) => new URL(u).pathname.slice(AT.length + 2));
  const { site } = files();
  for (const p of paths.filter((p) => p !== '')) assert.ok(site.includes(p), `the page asked for ${p}, which dist/ lacks`);
  // The code and styles dist/ ships are what the page loads.
  for (const f of site.filter((f) => /\.(js|wasm|css)$/.test(f))) assert.ok(paths.includes(f), `${f} is in dist/ but the page never loaded it`);
  await page.close();
});
