// `make dist`: the page as a self-contained static site. Usage: node web/dist.mjs SRC OUT
//
// What goes in is what the page references, followed from SRC/index.html: the HTML's src and
// href attributes, CSS's url() and @import, the web app manifest's icons, and in JS modules
// the static and dynamic imports, `new URL('…', import.meta.url)` (the worker, the
// wasm-bindgen glue's .wasm), the service worker a module registers, and any other string
// literal that names a file of SRC (such as a fetch path). Nothing else is copied, so the
// bench page, files beside the sample data and source maps stay out.
//
// Every file but index.html and the service worker is renamed NAME.HASH.EXT, HASH being the
// first HASH_LENGTH hex digits of the SHA-256 of the file as written (its references already
// renamed), so a file changes name when anything it loads changes. Directories are kept and
// references stay relative with only their last segment renamed, so the site works under any
// sub-path. The service worker (SRC/sw.js) keeps its name, so that a new deploy is found at
// the same address, and gets the list of the site's files and their version written into its
// line `const BUILD = null;`. Files of a COMPRESSIBLE type get .gz and .br copies beside them
// for hosts that serve them.
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readdirSync, readFileSync, renameSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { basename, dirname, extname, join, posix, relative, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';
import { brotliCompressSync, constants, gzipSync } from 'node:zlib';

export const HASH_LENGTH = 10;
/** Extensions of the files that get pre-compressed copies. */
export const COMPRESSIBLE = ['.html', '.js', '.mjs', '.css', '.svg', '.wasm', '.json', '.webmanifest', '.csv', '.md', '.txt'];
/** The copies' extensions. */
export const COPIES = ['.gz', '.br'];
const ENTRY = 'index.html';
/** The service worker, at the site's root so that its scope is the whole site. */
export const WORKER = 'sw.js';
/** The worker's line that the build replaces with the site's files and version. */
export const BUILD_LINE = 'const BUILD = null;';
/** The files that keep their name: the address a reader opens and the one the browser
 * checks for a new worker. */
const UNHASHED = [ENTRY, WORKER];
/** The types whose references are followed and renamed. */
const LINKING = ['.html', '.css', '.js', '.mjs', '.webmanifest'];

/** Thrown for what the user must fix (a missing file, an absolute URL); printed without a stack. */
class DistError extends Error {}

/** `name.ext` → `name.HASH.ext`. */
function hashedName(file, bytes) {
  const hash = createHash('sha256').update(bytes).digest('hex').slice(0, HASH_LENGTH);
  const ext = extname(file);
  return posix.join(posix.dirname(file), `${basename(file, ext)}.${hash}${ext}`);
}

/** The site's source directory (SRC), set once by main. */
let SRC = null;
const isFile = (file) => !file.startsWith('..') && existsSync(join(SRC, file)) && statSync(join(SRC, file)).isFile();
const isExternal = (spec) => spec === '' || /^[a-z][a-z0-9+.-]*:/i.test(spec) || spec.startsWith('#') || spec.startsWith('?');
const pathPart = (spec) => spec.split(/[?#]/)[0];

/**
 * The references in `text` (the file `file`, relative to the site's root) as
 * { start, end, target }: `text.slice(start, end)` is the URL, `target` the site file it names.
 */
function references(file, text) {
  const ext = extname(file);
  const dir = posix.dirname(file);
  const required = []; // [index of the URL, URL, directory it is relative to]: must name a file
  const collect = (re, group, base = dir) => {
    for (const m of text.matchAll(re)) required.push([m.index + m[0].lastIndexOf(m[group]), m[group], base]);
  };
  if (ext === '.html') collect(/\s(?:src|href)\s*=\s*(["'])([^"']*)\1/g, 2);
  if (ext === '.css') {
    collect(/url\(\s*(["']?)([^"')]+)\1\s*\)/g, 2);
    collect(/@import\s+(["'])([^"']+)\1/g, 2);
  }
  if (ext === '.webmanifest') collect(/"src"\s*:\s*(")([^"]*)"/g, 2);
  const optional = [];
  if (ext === '.js' || ext === '.mjs') {
    collect(/\b(?:import|export)\s*(?:[\w$*{}\s,]+?\s*from\s*)?(["'])([^"']+)\1/g, 2);
    collect(/\bimport\s*\(\s*(["'])([^"']+)\1\s*\)/g, 2);
    collect(/\bnew\s+URL\s*\(\s*(["'])([^"']+)\1\s*,\s*import\.meta\.url\s*\)/g, 2);
    // A service worker's URL is relative to the page.
    collect(/\bserviceWorker\s*\.\s*register\s*\(\s*(["'])([^"']+)\1/g, 2, '.');
    const taken = new Set(required.map(([i]) => i));
    for (const m of text.matchAll(/(["'`])([\w./-]+\.\w+)\1/g)) if (!taken.has(m.index + 1)) optional.push([m.index + 1, m[2]]);
  }
  const refs = [];
  for (const [start, spec, base] of required) {
    if (isExternal(spec)) continue;
    if (spec.startsWith('/')) throw new DistError(`${join(SRC, file)}: '${spec}' is an absolute path, which breaks the site under a sub-path; make it relative`);
    const target = posix.normalize(posix.join(base, pathPart(spec)));
    refs.push({ start, end: start + pathPart(spec).length, target });
  }
  // Any other string naming a file: resolved against the module's directory or the page's
  // (a fetch resolves against the page, or the worker's script in a worker).
  for (const [start, spec] of optional) {
    if (isExternal(spec) || spec.startsWith('/')) continue;
    const target = [posix.join(dir, spec), posix.normalize(spec)].find((t) => isFile(t));
    if (target) refs.push({ start, end: start + spec.length, target: posix.normalize(target) });
  }
  return refs;
}

/** Strips `//# sourceMappingURL=` comments: the maps are not shipped. */
const withoutSourceMaps = (text) => text.replace(/^\/\/[#@] sourceMappingURL=.*$/gm, '');

const sha256 = (bytes) => createHash('sha256').update(bytes).digest('hex');

/**
 * The service worker's text with BUILD filled: the site's `files` (path relative to the
 * root → { name, bytes }) by name, `index`, the SHA-256 of index.html, and `version`, a
 * hash of every file's name and content (so any change to the site is a new version).
 */
function serviceWorker(files, from) {
  if (!isFile(WORKER)) throw new DistError(`${join(SRC, WORKER)}, the service worker ${from} registers, is missing`);
  const text = withoutSourceMaps(readFileSync(join(SRC, WORKER), 'utf8'));
  const at = text.indexOf(BUILD_LINE);
  if (at < 0 || text.includes(BUILD_LINE, at + 1)) {
    throw new DistError(`${join(SRC, WORKER)} must hold the line \`${BUILD_LINE}\` once: the build writes the site's files there`);
  }
  const site = [...files.values()];
  const version = sha256(site.map(({ name, bytes }) => `${name} ${sha256(bytes)}\n`).sort().join('')).slice(0, HASH_LENGTH);
  const build = { version, index: sha256(files.get(ENTRY).bytes), files: site.map((f) => f.name).sort() };
  return Buffer.from(text.replace(BUILD_LINE, () => `const BUILD = ${JSON.stringify(build)};`), 'utf8');
}

/**
 * Builds the site: { files: Map(original path → { name, bytes }) }, each written after the
 * files it references (an import cycle cannot be content-hashed this way and is refused),
 * and the service worker, if a module registers one, last, with the list of the others.
 */
function build() {
  const done = new Map();
  const visiting = [];
  let worker = null; // the file that registers the service worker
  const visit = (file, from) => {
    if (done.has(file)) return;
    if (visiting.includes(file)) {
      throw new DistError(`import cycle ${[...visiting.slice(visiting.indexOf(file)), file].join(' → ')}: content-hashed names need modules that do not import each other in a cycle`);
    }
    if (!isFile(file)) {
      const hint = file.startsWith('pkg/') ? ' (`make wasm` builds pkg/)' : '';
      throw new DistError(`${join(SRC, file)}, referenced by ${from}, is missing${hint}`);
    }
    visiting.push(file);
    let bytes = readFileSync(join(SRC, file));
    if (LINKING.includes(extname(file))) {
      let text = withoutSourceMaps(bytes.toString('utf8'));
      const refs = references(file, text);
      for (const { target } of refs) {
        if (target === WORKER) worker ??= join(SRC, file);
        else if (target !== ENTRY) visit(target, join(SRC, file));
      }
      // Replaced from the end, so the earlier positions still hold; the unhashed keep their names.
      for (const r of refs.filter((r) => !UNHASHED.includes(r.target)).sort((a, b) => b.start - a.start)) {
        const url = text.slice(r.start, r.end);
        const renamed = url.slice(0, url.lastIndexOf('/') + 1) + basename(done.get(r.target).name);
        text = text.slice(0, r.start) + renamed + text.slice(r.end);
      }
      bytes = Buffer.from(text, 'utf8');
    }
    visiting.pop();
    done.set(file, { name: file === ENTRY ? ENTRY : hashedName(file, bytes), bytes });
  };
  visit(ENTRY, 'the site');
  if (worker) done.set(WORKER, { name: WORKER, bytes: serviceWorker(done, worker) });
  return done;
}

/** The site in `dir` (a build's OUT): its files' paths relative to it, `index.html`,
 * `sw.js` and the hashed names, without the compressed copies. */
export function siteFiles(dir) {
  return readdirSync(dir, { recursive: true, withFileTypes: true })
    .filter((d) => d.isFile() && !COPIES.includes(extname(d.name)))
    .map((d) => relative(dir, join(d.parentPath ?? d.path, d.name)).split(sep).join('/'));
}

function compress(bytes) {
  return {
    '.gz': gzipSync(bytes, { level: 9 }),
    '.br': brotliCompressSync(bytes, {
      params: { [constants.BROTLI_PARAM_QUALITY]: 11, [constants.BROTLI_PARAM_SIZE_HINT]: bytes.length },
    }),
  };
}

function main([src, out]) {
  if (!src || !out) throw new DistError('usage: node tools/dist.mjs SRC OUT');
  SRC = src;
  if (!isFile(ENTRY)) throw new DistError(`${join(src, ENTRY)} is missing`);
  const files = build();
  // Written beside OUT and moved into place, so a failed build leaves no half site.
  const partial = resolve(out) + '.partial';
  rmSync(partial, { recursive: true, force: true });
  const rows = [];
  for (const { name, bytes } of files.values()) {
    const path = join(partial, name);
    mkdirSync(dirname(path), { recursive: true });
    writeFileSync(path, bytes);
    const row = { name, bytes: bytes.length, gz: 0, br: 0 };
    if (COMPRESSIBLE.includes(extname(name))) {
      for (const [ext, packed] of Object.entries(compress(bytes))) {
        writeFileSync(path + ext, packed);
        row[ext.slice(1)] = packed.length;
      }
    }
    rows.push(row);
  }
  rmSync(out, { recursive: true, force: true });
  renameSync(partial, out);
  const kb = (n) => (n / 1024).toFixed(1).padStart(8);
  console.log(`${'bytes KB'.padStart(8)} ${'gzip KB'.padStart(8)} ${'brotli KB'.padStart(8)}  ${relative('.', out)}/`);
  const total = { name: 'total', bytes: 0, gz: 0, br: 0 };
  for (const r of rows.sort((a, b) => b.bytes - a.bytes)) {
    console.log(`${kb(r.bytes)} ${kb(r.gz)} ${kb(r.br)}  ${r.name}`);
    for (const k of ['bytes', 'gz', 'br']) total[k] += r[k];
  }
  console.log(`${kb(total.bytes)} ${kb(total.gz)} ${kb(total.br)}  total (${rows.length} files)`);
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  try {
    main(process.argv.slice(2));
  } catch (e) {
    if (!(e instanceof DistError)) throw e;
    console.error(`dist: ${e.message}`);
    process.exit(1);
  }
}
