// Offline use: registers the service worker (sw.js at the site's root; see there for what it
// caches) and, when a new version of the site has been installed beside the one this page
// runs, says so in a banner whose button lets the new version take over and reloads.
//
// It registers on the dev server too, where the unbuilt worker caches nothing: one path for
// both, and a worker a built site left at the same address is replaced there.

/** The message a waiting worker takes over on (sw.js). */
const SKIP_WAITING = 'skip-waiting';

/** The banner: a live region, empty (and so not shown) until a new version is ready. */
function banner(accept) {
  const el = document.createElement('div');
  el.className = 'update-banner';
  el.setAttribute('role', 'status');
  document.body.append(el);
  return () => {
    if (el.childElementCount) return;
    const reload = Object.assign(document.createElement('button'), { type: 'button', textContent: 'Reload' });
    const later = Object.assign(document.createElement('button'), { type: 'button', className: 'later', textContent: 'Not now' });
    reload.addEventListener('click', accept);
    later.addEventListener('click', () => el.replaceChildren());
    el.append(Object.assign(document.createElement('p'), { textContent: 'A new version of this page is ready.' }), reload, later);
  };
}

/** Registers the worker; call once the first view is drawn, so its downloads come after the page's. */
export function setup() {
  const sw = navigator.serviceWorker;
  if (!sw) return; // no service workers (an old browser, or a page not served over https)
  let registration = null;
  let accepted = false;
  const offer = banner(() => {
    accepted = true;
    if (registration?.waiting) registration.waiting.postMessage(SKIP_WAITING);
    else location.reload(); // it took over from another tab already
  });
  // The new worker took over: a reload gets its index.html and, through it, its files.
  sw.addEventListener('controllerchange', () => { if (accepted) location.reload(); });
  navigator.serviceWorker.register('sw.js').then((reg) => {
    registration = reg;
    const check = () => { if (reg.waiting && sw.controller) offer(); };
    reg.addEventListener('updatefound', () => {
      const w = reg.installing;
      w?.addEventListener('statechange', () => { if (w.state === 'installed') check(); });
    });
    check();
    // Looks for a new deploy now, not only at the browser's next check.
    if (navigator.onLine) reg.update().catch(() => {});
  }, (e) => console.warn('This page will not work offline: ' + e.message));
}
