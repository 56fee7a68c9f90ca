// The handout (js/print.js, style.css's print rules): the printed page has no buttons, keeps
// closed worked answers closed, draws its charts again at the paper's width and paginates into
// a PDF; "Print this exercise" and a table's print button print that part alone, and the page
// is whole again after the print. page.pdf() fires no beforeprint, so the tests fire it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { pageForFile, screenshot } from './harness.mjs';

let page;
pageForFile({ chart: '#fig9', ready: (s) => ({ page } = s) });

/** What the print shows: `[selector, shown]` for each of `selectors`, under print media. */
async function printed(selectors) {
  await page.emulateMedia({ media: 'print' });
  const shown = await page.evaluate((sels) => sels.map((s) => {
    const els = [...document.querySelectorAll(s)];
    return [s, els.filter((e) => e.checkVisibility()).length, els.length];
  }), selectors);
  await page.emulateMedia({ media: null });
  return Object.fromEntries(shown.map(([s, n, all]) => [s, { n, all }]));
}

/** Pages of a PDF of the page as it prints now, and the PDF. */
async function pdf(name) {
  const bytes = await page.pdf({ format: 'A4', path: `tests/e2e/artifacts/${name}.pdf` });
  return { pages: bytes.toString('latin1').match(/\/Type \/Page\b/g).length, bytes };
}

/** Fires what a browser fires around a print; `print()` itself does nothing in the tests. */
const beforePrint = () => page.evaluate(() => { window.print = () => {}; dispatchEvent(new Event('beforeprint')); });
const afterPrint = () => page.evaluate(() => dispatchEvent(new Event('afterprint')));

test('the whole page prints without its controls, charts redrawn at the paper width', async () => {
  const screenWidth = await page.$eval('#fig9', (c) => c.width);
  assert.ok(screenWidth > 680, `fig9 is ${screenWidth} px wide on screen`);
  await beforePrint();
  const widths = await page.$$eval('canvas[data-drawn="true"]', (cs) => cs.map((c) => [c.id, c.width]));
  const undrawn = await page.$$eval('canvas[data-chart]:not([data-drawn="true"])', (cs) => cs.filter((c) => c.checkVisibility()).map((c) => c.id));
  assert.deepEqual(undrawn, [], 'a print draws every chart, near the screen or not');
  assert.ok(widths.length >= 8, JSON.stringify(widths));
  for (const [id, w] of widths) assert.ok(w <= 680, `${id} is ${w} px wide for print`);
  const s = await printed(['button', 'details.ex-worked', 'canvas[data-drawn="true"]', 'h2', '.exercise']);
  assert.equal(s.button.n, 0, `${s.button.n} of ${s.button.all} buttons print`);
  assert.equal(s['details.ex-worked'].n, 0, 'a closed worked answer prints');
  assert.equal(s['canvas[data-drawn="true"]'].n, widths.length, 'every drawn chart prints');
  assert.equal(s.h2.n, s.h2.all);
  assert.equal(s['.exercise'].n, s['.exercise'].all);
  const { pages } = await pdf('handout');
  assert.ok(pages >= 10 && pages <= 40, `${pages} A4 pages`);
  await afterPrint();
  assert.equal(await page.$eval('#fig9', (c) => c.width), screenWidth, 'fig9 back at its box width');
});

test('one exercise prints alone, its worked answer only once revealed', async () => {
  const ex = '[data-exercise]:first-of-type';
  const name = await page.$eval(ex, (e) => e.dataset.exercise);
  const one = `[data-exercise="${name}"]`;
  await beforePrint();
  await page.click(`${one} button[data-print]`);
  let s = await printed(['h2', '.exercise', one, `${one} .ex-question`, `${one} details.ex-worked`, 'canvas']);
  assert.equal(s.h2.n, 0, 'a section heading prints with the exercise');
  assert.equal(s['.exercise'].n, 1);
  assert.equal(s[`${one} .ex-question`].n, 1, 'its question prints');
  assert.equal(s[`${one} details.ex-worked`].n, 0, 'its closed worked answer does not');
  assert.equal(s.canvas.n, 0);
  assert.equal((await pdf('exercise')).pages, 1);
  await page.$eval(`${one} details.ex-worked`, (d) => { d.open = true; });
  s = await printed([`${one} details.ex-worked`]);
  assert.equal(s[`${one} details.ex-worked`].n, 1, 'a revealed worked answer prints');
  await page.$eval(`${one} details.ex-worked`, (d) => { d.open = false; });
  await afterPrint();
  s = await printed(['h2', '.exercise']);
  assert.equal(s.h2.n, s.h2.all, 'after the print, the whole page prints again');
  assert.equal(s['.exercise'].n, s['.exercise'].all);
});

test('a table prints alone from its print button, and looks like a table on paper', async () => {
  const sel = 'table[data-result="noise-terms"]';
  await beforePrint();
  await page.click(`[data-print='${sel}']`);
  const s = await printed(['h2', sel, `${sel} tbody tr`, 'canvas', '.exercise']);
  assert.equal(s.h2.n + s.canvas.n + s['.exercise'].n, 0);
  assert.equal(s[sel].n, 1);
  assert.ok(s[`${sel} tbody tr`].n >= 4, `${s[`${sel} tbody tr`].n} rows print`);
  await page.emulateMedia({ media: 'print' });
  await screenshot(page, 'print-table');
  await page.emulateMedia({ media: null });
  await afterPrint();
});
