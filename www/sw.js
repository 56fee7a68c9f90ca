// The service worker: the built site offline after one visit (js/offline.js registers it).
//
// `make dist` (web/dist.mjs) fills BUILD with the site's files (paths relative to this
// worker, which sits at the site's root, so its scope is the site wherever it is hosted),
// the SHA-256 of index.html and a version, the hash of every file's name and content. A
// new deploy is thus a new worker, with a cache of its own (named by the scope and the
// version) that it fills before it is installed. Each worker answers only from its own
// cache: every file but index.html is named by its content's hash, and index.html, the one
// file of a fixed name, comes from the same cache as the files it names, so a page never
// gets files of two versions. An installed update waits until the page says to take over
// (message SKIP_WAITING, after the reader accepted the page's "new version" banner); on
// activation it deletes the other versions' caches, and the page reloads into the new one.
//
// Unbuilt (www/ as it is, on the dev server) BUILD stays null: the files have their plain
// names, so a cache could not tell versions apart. This worker then caches nothing and
// handles no fetch (every request goes to the network, so an edited file shows at the next
// reload), and it deletes what a built site's worker cached at the same address.
const BUILD = null;

/** The message the page sends to a waiting worker to take over (js/offline.js). */
const SKIP_WAITING = 'skip-waiting';
const SCOPE = self.registration.scope;
const PREFIX = `gyroarray ${SCOPE} `;
const CACHE = BUILD && PREFIX + BUILD.version;

/** Deletes this site's caches but `keep` (all of them for null). */
async function deleteCachesBut(keep) {
  for (const name of await caches.keys()) if (name.startsWith(PREFIX) && name !== keep) await caches.delete(name);
}

const hex = (buffer) => [...new Uint8Array(buffer)].map((b) => b.toString(16).padStart(2, '0')).join('');

/** The responses for every file of BUILD, fetched, then stored: one missing, or an
 * index.html of another deploy, fails the install (the browser tries again later). */
async function precache() {
  const fetched = await Promise.all(BUILD.files.map(async (file) => {
    // index.html is asked of the server itself (no HTTP cache) as the site's address, and
    // must be the one this worker was built with: a deploy may have replaced it since.
    const isIndex = file === 'index.html';
    const r = await fetch(isIndex ? SCOPE : new URL(file, SCOPE), { cache: isIndex ? 'reload' : 'default' });
    if (!r.ok) throw new Error(`${file}: HTTP ${r.status}`);
    if (!isIndex) return [file, r];
    const bytes = await r.arrayBuffer();
    const sha = hex(await crypto.subtle.digest('SHA-256', bytes));
    if (sha !== BUILD.index) throw new Error(`index.html is not this version's (SHA-256 ${sha}, not ${BUILD.index})`);
    return [file, new Response(bytes, { headers: r.headers })];
  }));
  const cache = await caches.open(CACHE);
  await Promise.all(fetched.map(([file, r]) => cache.put(new URL(file, SCOPE), r)));
}

self.addEventListener('message', (event) => {
  if (event.data === SKIP_WAITING) self.skipWaiting();
});

if (BUILD) {
  const files = new Set(BUILD.files);
  const scopePath = new URL(SCOPE).pathname;
  self.addEventListener('install', (event) => event.waitUntil(precache()));
  self.addEventListener('activate', (event) => event.waitUntil((async () => {
    await deleteCachesBut(CACHE);
    // The first visit's page, loaded from the network, is served from the cache from now on.
    await self.clients.claim();
  })()));
  self.addEventListener('fetch', (event) => {
    const request = event.request;
    if (request.method !== 'GET' || !request.url.startsWith(SCOPE)) return;
    const path = new URL(request.url).pathname.slice(scopePath.length);
    const file = path === '' ? 'index.html' : path; // any query (a shared link's settings) is the page's
    if (!files.has(file)) return;
    event.respondWith(caches.open(CACHE)
      .then((cache) => cache.match(new URL(file, SCOPE)))
      .then((cached) => cached ?? fetch(request)));
  });
} else {
  self.addEventListener('activate', (event) => event.waitUntil(deleteCachesBut(null)));
}
