// Drawing chart specs, filling result tables, and the export buttons under each figure.
// Text from data (labels, column names) is always set with textContent, never as HTML.
import { chartCsv, chartSvg, drawChart, tableCsv } from '../pkg/gyroarray_web.js';
import { printButton } from './print.js';

const specs = new Map(); // canvas id -> spec JSON text, for exports

/** Sizes `canvas` to its box's width (or `widthPx`), at most its written width, and its written height. */
function fit(canvas, widthPx) {
  canvas.dataset.w ??= String(canvas.width);
  canvas.dataset.h ??= String(canvas.height);
  const w0 = Number(canvas.dataset.w);
  const h = Number(canvas.dataset.h);
  const box = widthPx ?? canvas.parentElement.clientWidth;
  const w = box > 0 ? Math.min(w0, Math.round(box)) : w0;
  if (canvas.width !== w) canvas.width = w;
  if (canvas.height !== h) canvas.height = h;
}

/** The caption the core wrote for the chart (Figure 2's steps, Figure 11's −3 dB point). */
function caption(canvas, spec) {
  const cap = canvas.closest('figure')?.querySelector('figcaption');
  if (cap && spec.caption && (canvas.id === 'fig2' || canvas.id === 'fig11')) cap.textContent = spec.caption;
}

/** Draws `spec` (object or JSON text) on the canvas `id` in a task of its own once near the screen. */
export function draw(id, spec) {
  const canvas = document.getElementById(id);
  if (!canvas || !spec) return;
  const json = typeof spec === 'string' ? spec : JSON.stringify(spec);
  const object = typeof spec === 'string' ? JSON.parse(spec) : spec;
  caption(canvas, object);
  canvas.dataset.chart = object.kind;
  specs.set(id, json);
  const fig = canvas.closest('figure');
  if (fig) fig.hidden = false;
  if (fig && !fig.querySelector('.exports')) addExports(fig, id);
  whenNear(canvas, () => { waiting.add(id); schedule(); });
}

const MIN_PLOT_PX = 180;
const plotHeights = (b) => Array.from({ length: b.length / 4 }, (_, i) => b[4 * i + 3] - b[4 * i + 1]);

/** Draws the chart at its box's width (or `widthPx`), taller if a plot is under MIN_PLOT_PX. */
function paint(canvas, widthPx) {
  fit(canvas, widthPx);
  let boxes = drawChart(canvas, specs.get(canvas.id));
  for (let tries = 0; tries < 3; tries++) {
    const heights = plotHeights(boxes);
    const short = MIN_PLOT_PX - Math.min(...heights);
    if (!(short > 0)) break;
    canvas.height += (short + 2) * heights.length;
    boxes = drawChart(canvas, specs.get(canvas.id));
  }
  canvas.dataset.plots = boxes.join(' ');
  canvas.dataset.drawn = 'true';
}

const pending = new Map();
const nearNow = new WeakSet();
const observer = new IntersectionObserver((entries) => {
  for (const e of entries) {
    if (!e.isIntersecting) { nearNow.delete(e.target); continue; }
    nearNow.add(e.target);
    const fn = pending.get(e.target);
    pending.delete(e.target);
    fn?.();
  }
}, { rootMargin: '100% 0px' });

/** Calls `fn` once `el` is within a screen of the viewport: at once if it is, else when it comes
 * near (scrolled to, shown) or before a print. A later call for the same `el` replaces `fn`. */
export function whenNear(el, fn) {
  observer.observe(el);
  if (nearNow.has(el)) {
    pending.delete(el);
    fn();
  } else pending.set(el, fn);
}

const waiting = new Set();
let scheduled = false;
function schedule() {
  if (!scheduled) { scheduled = true; setTimeout(paintNext); }
}

/** Paints the waiting chart nearest the screen, then the next in another task. */
function paintNext() {
  scheduled = false;
  let next = null;
  let gap = Infinity;
  for (const id of waiting) {
    const el = document.getElementById(id);
    if (!el) { waiting.delete(id); continue; } // its canvas left the page before its turn
    const r = el.getBoundingClientRect();
    const d = Math.max(0, r.top - innerHeight, -r.bottom);
    if (d < gap) [next, gap] = [el, d];
  }
  if (!next) return;
  waiting.delete(next.id);
  if (!next.closest('figure')?.hidden) paint(next);
  schedule();
}

/** Draws every chart (waiting ones too) at its box's width, or at most `widthPx` (a printed page's). */
export function redraw(widthPx) {
  for (const id of specs.keys()) {
    const canvas = document.getElementById(id);
    const queued = waiting.delete(id);
    if (canvas?.dataset.drawn === 'true' || queued) paint(canvas, widthPx);
  }
}

/** Chart width on paper, CSS px: A4's 210 mm (and Letter's 216) less 2 × 15 mm margins. */
const PAPER_PX = 680;
// Everything is drawn for a print (charts at the paper's width), at their box's width after it.
let printing = false;
addEventListener('beforeprint', () => {
  if (printing) return;
  printing = true;
  for (const [el, fn] of pending) { pending.delete(el); fn(); }
  redraw(PAPER_PX);
});
addEventListener('afterprint', () => { if (printing) { printing = false; redraw(); } });

let resizeTimer = null;
addEventListener('resize', () => {
  clearTimeout(resizeTimer);
  resizeTimer = setTimeout(() => redraw(), 150);
});

/** The scrolling, focusable region (made on first use) a wide result table scrolls in. */
function region(el, label) {
  let box = el.parentElement;
  if (!box.classList.contains('table-scroll')) {
    box = Object.assign(document.createElement('div'), { className: 'table-scroll', tabIndex: 0 });
    box.setAttribute('role', 'region');
    el.before(box);
    box.append(el);
  }
  box.setAttribute('aria-label', label);
  return box;
}

// What a table without a caption of its own holds: its region's label and its CSV button's.
const TABLE_TITLES = {
  'data-summary': "the file's summary",
  gain: 'the filter gain and bandwidth',
  fig4: 'Figure 4 in numbers',
  'noise-terms': 'the noise terms',
  correlation: 'the correlation estimates',
  'monte-carlo': 'the Monte Carlo spread',
};

/** A table's name: its TABLE_TITLES entry, else its caption's first sentence. */
function tableTitle(name, data) {
  if (TABLE_TITLES[name]) return TABLE_TITLES[name];
  const first = data?.caption ? data.caption.split(/[.:]/)[0].trim() : '';
  // A model table's caption starts with its channel's name.
  if (first && name.startsWith('model-')) return `the model fit of ${first}`;
  return first && first.length <= 60 ? first : `table ${name}`;
}

/** Fills `<table data-result=name>` from a module's table (`{head, rows: [[{text, value?,
 * std_err?, verdict?: {kind, words}}]], caption?}`, text formatted by the core), or empties it when `data` is null. */
export function table(name, data) {
  const el = document.querySelector(`table[data-result="${name}"]`);
  if (!el) return;
  el.replaceChildren();
  const box = region(el, tableTitle(name, data));
  if (!data) {
    if (box.nextElementSibling?.dataset.tableBar === name) box.nextElementSibling.remove();
    box.hidden = true;
    return;
  }
  box.hidden = false;
  if (data.caption) el.createCaption().textContent = data.caption;
  const head = el.createTHead().insertRow();
  for (const h of data.head) {
    const th = document.createElement('th');
    th.textContent = h;
    th.scope = 'col';
    head.append(th);
  }
  const body = el.createTBody();
  for (const row of data.rows) {
    const tr = body.insertRow();
    row.forEach((c, i) => {
      const cell = i === 0 ? document.createElement('th') : document.createElement('td');
      if (i === 0) cell.scope = 'row';
      cell.textContent = c.text;
      if (c.verdict) {
        const v = Object.assign(document.createElement('span'), { className: 'verdict', textContent: ` (${c.verdict.words})` });
        v.dataset.verdict = c.verdict.kind;
        cell.append(v);
      }
      if (typeof c.value === 'number') cell.dataset.value = String(c.value);
      tr.append(cell);
    });
  }
  addTableExport(box, name, data);
}

export function download(name, content, type) {
  const url = URL.createObjectURL(content instanceof Blob ? content : new Blob([content], { type }));
  const a = Object.assign(document.createElement('a'), { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

function button(label, onClick) {
  const b = Object.assign(document.createElement('button'), { type: 'button', textContent: label });
  b.addEventListener('click', onClick);
  return b;
}

/** A figure's name in its export buttons: its caption's "Figure N", else its canvas's label. */
function figureName(fig, canvas) {
  const caption = fig.querySelector('figcaption')?.textContent ?? '';
  const m = /^(Figures? [\w()/ –]+?)(:|\s(?:for|of)\s)/.exec(caption);
  return m ? m[1].trim() : (canvas.getAttribute('aria-label') ?? canvas.id).split(':')[0];
}

function addExports(fig, id) {
  const bar = document.createElement('div');
  bar.className = 'exports';
  const canvas = document.getElementById(id);
  const name = figureName(fig, canvas);
  const named = (label, what, f) => {
    const b = button(label, f);
    b.dataset.exportChart = id;
    b.setAttribute('aria-label', `${name} as ${what}`);
    b.title = `${name} as ${what}`;
    return b;
  };
  bar.append(
    named(`${name} as PNG`, 'PNG', () => canvas.toBlob((blob) => download(`${id}.png`, blob), 'image/png')),
    named('SVG', 'SVG', () => download(`${id}.svg`, chartSvg(specs.get(id), canvas.width, canvas.height), 'image/svg+xml')),
    named('CSV data', 'CSV data', () => download(`${id}.csv`, chartCsv(specs.get(id)), 'text/csv')),
  );
  fig.append(bar);
}

function addTableExport(box, name, data) {
  let bar = box.nextElementSibling;
  if (!bar || !bar.classList.contains('exports') || bar.dataset.tableBar !== name) {
    bar = document.createElement('div');
    bar.className = 'exports';
    bar.dataset.tableBar = name;
    box.after(bar);
  }
  const title = tableTitle(name, data);
  // A sentence's capital for the page's own words, never for a name from a file.
  const text = title.startsWith('the ') ? `T${title.slice(1)}` : title;
  const b = button(`${text} as CSV`, () => download(`${name}-table.csv`, tableCsv(JSON.stringify(data)), 'text/csv'));
  b.dataset.exportTable = name;
  bar.replaceChildren(b, printButton(`Print ${title}`, `table[data-result="${name}"]`));
}

