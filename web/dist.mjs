// `make dist`: the page as a self-contained static site. Usage: node tools/dist.mjs SRC OUT
//
// What goes in is what the page references, followed from SRC/index.html: the HTML's src and
// href attributes, CSS's url() and @import, and in JS modules the static and dynamic imports,
// `new URL('…', import.meta.url)` (the worker, the wasm-bindgen glue's .wasm) and any other
// string literal that names a file of SRC (such as a fetch path). Nothing else is copied, so
// the bench page, files beside the sample data and source maps stay out.
//
// Every file but index.html is renamed NAME.HASH.EXT, HASH being the first HASH_LENGTH hex
// digits of the SHA-256 of the file as written (its references already renamed), so a file
// changes name when anything it loads changes. Directories are kept and references stay
// relative with only their last segment renamed, so the site works under any sub-path.
// Files of a COMPRESSIBLE type get .gz and .br copies beside them for hosts that serve them.
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readFileSync, renameSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { basename, dirname, extname, join, posix, relative, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { brotliCompressSync, constants, gzipSync } from 'node:zlib';

export const HASH_LENGTH = 10;
/** Extensions of the files that get pre-compressed copies. */
export const COMPRESSIBLE = ['.html', '.js', '.mjs', '.css', '.svg', '.wasm', '.json', '.csv', '.md', '.txt'];
/** The copies' extensions. */
export const COPIES = ['.gz', '.br'];
const ENTRY = 'index.html';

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
  const required = []; // [index of the URL, URL]: must name a file
  const collect = (re, group) => {
    for (const m of text.matchAll(re)) required.push([m.index + m[0].lastIndexOf(m[group]), m[group]]);
  };
  if (ext === '.html') collect(/\s(?:src|href)\s*=\s*(["'])([^"']*)\1/g, 2);
  if (ext === '.css') {
    collect(/url\(\s*(["']?)([^"')]+)\1\s*\)/g, 2);
    collect(/@import\s+(["'])([^"']+)\1/g, 2);
  }
  const optional = [];
  if (ext === '.js' || ext === '.mjs') {
    collect(/\b(?:import|export)\s*(?:[\w$*{}\s,]+?\s*from\s*)?(["'])([^"']+)\1/g, 2);
    collect(/\bimport\s*\(\s*(["'])([^"']+)\1\s*\)/g, 2);
    collect(/\bnew\s+URL\s*\(\s*(["'])([^"']+)\1\s*,\s*import\.meta\.url\s*\)/g, 2);
    const taken = new Set(required.map(([i]) => i));
    for (const m of text.matchAll(/(["'`])([\w./-]+\.\w+)\1/g)) if (!taken.has(m.index + 1)) optional.push([m.index + 1, m[2]]);
  }
  const dir = posix.dirname(file);
  const refs = [];
  for (const [start, spec] of required) {
    if (isExternal(spec)) continue;
    if (spec.startsWith('/')) throw new DistError(`${join(SRC, file)}: '${spec}' is an absolute path, which breaks the site under a sub-path; make it relative`);
    const target = posix.normalize(posix.join(dir, pathPart(spec)));
    refs.push({ start, end: start + pathPart(spec).length, target });
  }
  // Any other string naming a file: resolved against the module's directory or the page's
  // (a fetch resolves against the page, or the worker's script in a worker).
  for (const [start, spec] of optional) {
    if (isExternal(spec) || spec.startsWith('/')) continue;
    const target = [posix.join(dir, spec), posix.normalize(spec)].find((t) => isFile(t));
    if (target) refs.push({ start, end: start + spec.length, target: posix.normalize(target) });
  }
  return refs.filter((r) => r.target !== ENTRY);
}

/** Strips `//# sourceMappingURL=` comments: the maps are not shipped. */
const withoutSourceMaps = (text) => text.replace(/^\/\/[#@] sourceMappingURL=.*$/gm, '');

/**
 * Builds the site: { files: Map(original path → { name, bytes }) }, each written after the
 * files it references (an import cycle cannot be content-hashed this way and is refused).
 */
function build() {
  const done = new Map();
  const visiting = [];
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
    if (['.html', '.css', '.js', '.mjs'].includes(extname(file))) {
      let text = withoutSourceMaps(bytes.toString('utf8'));
      const refs = references(file, text);
      for (const r of refs) visit(r.target, join(SRC, file));
      // Replaced from the end, so the earlier positions still hold.
      for (const r of refs.sort((a, b) => b.start - a.start)) {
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
  return done;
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
