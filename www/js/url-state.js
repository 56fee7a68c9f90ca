// The URL carries the page's state beyond section 1's fields (which sim-section.js writes
// after each run): section 4's ρ list, largest N and M, and the Monte Carlo's runs, as
// `page.*` parameters, so a shared link reopens every section as it was. The preset needs
// no parameter of its own: the menu names the preset section 1's fields equal. The exercise
// open is in the fragment, `#ex=NAME`: a teacher's link opens that exercise with the settings
// (section 1's fields, the seed among them) its query carries.

/** URL parameter -> the field it restores. */
export const PAGE_PARAMS = { 'page.rhos': 't-rhos', 'page.nmax': 't-nmax', 'page.m': 't-m', 'page.runs': 'mc-runs' };

/** Whether `key` is one of this module's parameters (not a config key). */
export const isPageParam = (key) => key in PAGE_PARAMS;

function save() {
  const params = new URLSearchParams(location.search);
  for (const [key, id] of Object.entries(PAGE_PARAMS)) {
    const v = document.getElementById(id).value;
    if (v.trim() === '') params.delete(key); else params.set(key, v);
  }
  history.replaceState(null, '', '?' + params.toString() + location.hash);
}

/** Section 1's parameters `formParams` with this module's current ones added. */
export function withPageParams(formParams) {
  const current = new URLSearchParams(location.search);
  for (const key of Object.keys(PAGE_PARAMS)) if (current.has(key)) formParams.set(key, current.get(key));
  return formParams;
}

/** Fills the fields from the URL (telling their forms, so section 4 redraws), then keeps
 * the URL up to date as they are edited. */
export function setup() {
  const params = new URLSearchParams(location.search);
  for (const [key, id] of Object.entries(PAGE_PARAMS)) {
    const el = document.getElementById(id);
    if (params.has(key)) {
      el.value = params.get(key);
      el.dispatchEvent(new Event('input', { bubbles: true }));
    }
    el.addEventListener('input', save);
  }
}

/** The exercise the URL's fragment opens (`#ex=NAME`), or null. */
export function exerciseFromHash() {
  const m = /^#ex=([\w-]+)$/.exec(location.hash);
  return m ? m[1] : null;
}

/** Makes `#ex=NAME` the URL's fragment, keeping its query. */
export function setExerciseHash(name) {
  const hash = '#ex=' + name;
  if (location.hash !== hash) history.replaceState(null, '', location.search + hash);
}
