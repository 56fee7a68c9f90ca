// Phone and keyboard: at 390 px nothing scrolls sideways, result tables scroll inside
// focusable regions, a skip link leads in, every control shows a focus ring (the file
// chooser's label included), and axe-core finds no serious or critical violation after
// each preset of section 1 and each of section 8's buttons.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { pageForFile, shots } from './harness.mjs';

const AXE = readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');

let page;
pageForFile({ chart: '#fig9', ready: (s) => ({ page } = s) });

/** axe-core's serious and critical violations on the page, as "rule: selector" lines. */
async function axe() {
  if (!await page.evaluate(() => typeof window.axe === 'object')) await page.evaluate(AXE);
  assert.match(await page.evaluate(() => window.axe.version), /^4\.14\./);
  return page.evaluate(async () => {
    const r = await window.axe.run(document, { resultTypes: ['violations'] });
    return r.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical')
      .flatMap((v) => v.nodes.map((n) => `${v.id} (${v.impact}): ${n.target.join(' ')}`));
  });
}

const sideways = () => page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);

async function simPreset(name) {
  await page.evaluate(() => { document.querySelector('#sim-status').textContent = ''; });
  await page.selectOption('#preset', name);
  await page.waitForFunction(() => /analysed them in|failed/.test(document.querySelector('#sim-status').textContent), null, { timeout: 120000 });
}

async function paperButton(name) {
  await page.evaluate(() => { document.querySelector('#paper-status').textContent = ''; });
  await page.click(`[data-preset="${name}"]`);
  await page.waitForFunction(() => /computed|drawn|failed/.test(document.querySelector('#paper-status').textContent), null, { timeout: 180000 });
}

test('at 390 px nothing scrolls sideways, after every preset, and tables scroll in focusable regions', async () => {
  await page.setViewportSize({ width: 390, height: 844 });
  await page.waitForTimeout(400); // the charts are redrawn for the new width
  assert.equal(await sideways(), 0, 'no horizontal scroll on load');
  const names = await page.$$eval('#preset option', (os) => os.map((o) => o.value).filter(Boolean));
  for (const name of names) {
    await simPreset(name);
    assert.equal(await sideways(), 0, `no horizontal scroll after ${name}`);
    assert.deepEqual(await axe(), [], `axe after preset ${name}`);
  }
  for (const name of ['table1', 'fig2', 'fig4', 'tables2-4', 'table5', 'fig11']) {
    await paperButton(name);
    assert.equal(await sideways(), 0, `no horizontal scroll after ${name}`);
    assert.deepEqual(await axe(), [], `axe after section 8's ${name}`);
  }
  const tables = await page.$$eval('table.result', (ts) => ts.filter((t) => t.rows.length > 0).map((t) => {
    const box = t.parentElement;
    return { name: t.dataset.result, region: box.classList.contains('table-scroll') && box.tabIndex === 0
      && box.getAttribute('role') === 'region' && (box.getAttribute('aria-label') ?? '').length > 0 };
  }));
  assert.ok(tables.length >= 8, `${tables.length} filled tables`);
  for (const t of tables) assert.ok(t.region, `table ${t.name} sits in a focusable region`);
  // A wide table scrolls inside its region rather than widening the page.
  const wide = await page.$eval('table[data-result="table1"]', (t) => [t.scrollWidth, t.parentElement.clientWidth]);
  assert.ok(wide[0] > wide[1], `Table 1 (${wide[0]} px) is wider than its region (${wide[1]} px)`);
  // Chart text stays legible: canvases are drawn at their box's width, not scaled down.
  const canvases = await page.$$eval('canvas[data-drawn="true"]', (cs) => cs.map((c) => [c.id, c.width, c.getBoundingClientRect().width]));
  for (const [id, w, shown] of canvases) assert.ok(Math.abs(w - shown) <= 3, `${id}: drawn ${w} px wide, shown ${shown} px`);
  await shots(page, '#paper', 'phone-paper');
  await shots(page, '#correlation', 'phone-correlation');
  await page.setViewportSize({ width: 1280, height: 800 });
});

test('a skip link comes first, and every control shows a focus ring from the keyboard', async () => {
  await page.setViewportSize({ width: 1280, height: 800 });
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  await page.keyboard.press('Tab');
  const first = await page.evaluate(() => ({ cls: document.activeElement.className, href: document.activeElement.getAttribute('href'), top: document.activeElement.getBoundingClientRect().top }));
  assert.equal(first.cls, 'skip');
  assert.ok(first.top >= 0, 'the skip link is shown when focused');
  await shots(page, null, 'skip-link');
  await page.keyboard.press('Enter');
  assert.equal(await page.evaluate(() => document.activeElement.id), first.href.slice(1));
  // Tab through the whole page: each stop has a visible outline (the file input's on its label).
  const seen = new Set();
  const missing = [];
  for (let i = 0; i < 400; i++) {
    await page.keyboard.press('Tab');
    const stop = await page.evaluate(() => {
      const el = document.activeElement;
      if (!el || el === document.body) return null;
      const ring = (e) => { const s = getComputedStyle(e); return s.outlineStyle !== 'none' && parseFloat(s.outlineWidth) >= 2; };
      const shown = el.type === 'file' ? ring(el.closest('.drop').querySelector('.filebutton')) : ring(el);
      return { key: el.id || el.dataset.exportTable || el.dataset.exportChart + el.textContent || el.outerHTML.slice(0, 60), shown, file: el.type === 'file' };
    });
    if (!stop || seen.has(stop.key)) break;
    seen.add(stop.key);
    if (!stop.shown) missing.push(stop.key);
    if (stop.file) await shots(page, '#drop', 'focus-file-chooser');
  }
  assert.ok(seen.size > 40, `${seen.size} tab stops`);
  assert.ok(seen.has('data-file'), 'the file chooser is a tab stop');
  assert.deepEqual(missing, []);
});
