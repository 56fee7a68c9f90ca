// A static server for a built site (`make dist`'s dist/), as a host that serves pre-compressed
// files would: for a file with a .br or .gz copy beside it, the copy the request's
// Accept-Encoding allows (br first), with Content-Encoding and Vary; hashed names (every file
// but index.html) cached for a year, index.html revalidated. Only for `make lighthouse`.
//
//   node tests/bench/lighthouse/serve.mjs DIR [PORT]      (PORT 0: a free one; prints the URL)
import { createServer } from 'node:http';
import { existsSync, readFileSync, statSync } from 'node:fs';
import { extname, join, normalize, sep } from 'node:path';

const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8', '.svg': 'image/svg+xml', '.wasm': 'application/wasm', '.json': 'application/json',
  '.webmanifest': 'application/manifest+json', '.csv': 'text/csv; charset=utf-8', '.png': 'image/png', '.txt': 'text/plain; charset=utf-8',
};
/** Content-Encoding of each copy, in the order they are preferred. */
const ENCODINGS = [['br', '.br'], ['gzip', '.gz']];
const HASHED = /\.[0-9a-f]{10}\.[^./]+$/;

/** Starts serving `dir` on 127.0.0.1:`port`; resolves to { url, close }. */
export function serveSite(dir, port = 0) {
  const root = normalize(dir + sep);
  const server = createServer((req, res) => {
    let path = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    if (path.endsWith('/')) path += 'index.html';
    const file = normalize(join(root, path));
    if (!file.startsWith(root) || !existsSync(file) || !statSync(file).isFile()) {
      res.writeHead(404, { 'Content-Type': 'text/plain' }).end('not found');
      return;
    }
    const accepted = (req.headers['accept-encoding'] ?? '').split(',').map((s) => s.trim().split(';')[0]);
    const [encoding, copy] = ENCODINGS.find(([enc, ext]) => accepted.includes(enc) && existsSync(file + ext)) ?? [null, ''];
    const headers = {
      'Content-Type': TYPES[extname(file)] ?? 'application/octet-stream',
      'Cache-Control': HASHED.test(file) ? 'public, max-age=31536000, immutable' : 'no-cache',
      'Vary': 'Accept-Encoding',
    };
    if (encoding) headers['Content-Encoding'] = encoding;
    const body = readFileSync(file + copy);
    headers['Content-Length'] = body.length;
    res.writeHead(200, headers).end(req.method === 'HEAD' ? undefined : body);
  });
  return new Promise((resolve, reject) => {
    server.on('error', reject);
    server.listen(port, '127.0.0.1', () => resolve({
      url: `http://127.0.0.1:${server.address().port}/`,
      close: () => new Promise((r) => server.close(r)),
    }));
  });
}

if (import.meta.url === `file://${process.argv[1]}`) {
  const [dir, port] = process.argv.slice(2);
  if (!dir) throw new Error('usage: node serve.mjs DIR [PORT]');
  const { url } = await serveSite(dir, Number(port ?? 0));
  console.log(`serving ${dir} at ${url}`);
}
