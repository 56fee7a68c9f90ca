// Nothing stale: results computed for earlier settings of section 1 are marked "out of
// date — re-run" as soon as a field changes, a chart drawn by section 8 says whose settings
// it shows, and the Allan section warns when the simulated input moves.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { pageForFile, shots } from './harness.mjs';

let page;
pageForFile({ chart: '#fig9', ready: (s) => ({ page } = s) });

/** Whether the result (canvas id or table name) is marked out of date. */
const stale = (id) => page.evaluate((id) => {
  const el = document.getElementById(id) ?? document.querySelector(`table[data-result="${id}"]`);
  const holder = el.closest('figure') ?? el.closest('.table-scroll') ?? el;
  const note = holder.previousElementSibling;
  return holder.dataset.stale === 'true' && !!note && note.classList.contains('stale-note')
    && note.textContent.startsWith('out of date — re-run');
}, id);
const banner = () => page.isVisible('#stale-banner');

async function rerun() {
  await page.evaluate(() => { document.querySelector('#sim-status').textContent = ''; });
  await page.click('#simulate');
  await page.waitForFunction(() => /analysed them in/.test(document.querySelector('#sim-status').textContent), null, { timeout: 60000 });
}

test('a changed field marks the run\'s results out of date at once; the live figures are redrawn instead', async () => {
  assert.equal(await banner(), false);
  assert.equal(await stale('noise-terms'), false);
  await page.fill('#f-rrw-rho', '0.3');
  // At once: no waiting for a run or a timer.
  assert.equal(await banner(), true);
  for (const id of ['noise-terms', 'fig9', 'fig12', 'fig5a', 'correlation']) assert.equal(await stale(id), true, id);
  // Figures 2 and 11 and the gain table follow ρ live (in the worker): then they are current.
  for (let i = 0; i < 200 && await stale('gain'); i++) await page.waitForTimeout(100);
  assert.equal(await stale('gain'), false);
  assert.equal(await stale('fig11'), false);
  assert.equal(await stale('noise-terms'), true);
  await shots(page, '#allan', 'stale-allan');
  // Back to the run's settings: nothing is out of date.
  await page.fill('#f-rrw-rho', '-0.13');
  assert.equal(await stale('noise-terms'), false);
  // The live figures, drawn for ρ = 0.3, are out of date until their update for −0.13 lands.
  await page.waitForFunction(() => document.querySelector('#stale-banner').hidden, null, { timeout: 20000 });
  // The banner's button re-runs.
  await page.fill('#f-seed', '2');
  assert.equal(await stale('fig9'), true);
  await page.evaluate(() => { document.querySelector('#sim-status').textContent = ''; });
  await page.click('#stale-rerun');
  await page.waitForFunction(() => /analysed them in/.test(document.querySelector('#sim-status').textContent), null, { timeout: 60000 });
  assert.equal(await banner(), false);
  assert.equal(await stale('fig9'), false);
  await page.fill('#f-seed', '1');
  await rerun();
});

test('a chart drawn by section 8 says it shows the paper\'s settings, and section 1 takes it back', async () => {
  await page.click('[data-preset="fig2"]');
  await page.waitForFunction(() => /computed in/.test(document.querySelector('#paper-status').textContent), null, { timeout: 60000 });
  const note = () => page.evaluate(() => {
    const p = document.getElementById('fig2').closest('figure').previousElementSibling;
    return p && p.classList.contains('shows-note') ? p.textContent : null;
  });
  assert.match(await note(), /^Drawn by section 8's “Figure 2.*” button for the paper's settings \(Figure 2: ARW 0\.1667/);
  assert.match(await note(), /not section 1's/);
  await shots(page, '#fusion', 'stale-preset-fig2');
  // A change of section 1's filter redraws Figure 2 for section 1 (live), and the note goes.
  await page.fill('#f-qw', '11000');
  await page.waitForFunction(() => {
    const p = document.getElementById('fig2').closest('figure').previousElementSibling;
    return !p || !p.classList.contains('shows-note');
  }, null, { timeout: 20000 });
  await page.fill('#f-qw', '11500');
});

test('the Allan section warns when the simulated input moves, and not for a static test', async () => {
  assert.equal(await page.isVisible('#input-note'), false);
  await page.selectOption('#f-input', 'sine');
  await page.fill('#f-in-f', '0.1');
  await rerun();
  assert.equal(await page.isVisible('#input-note'), true);
  assert.match(await page.textContent('#input-note'), /^The true input rate ω\(t\) is a sine, not zero: its motion is in every output/);
  await shots(page, '#allan', 'input-note');
  await page.selectOption('#f-input', 'zero');
  await rerun();
  assert.equal(await page.isVisible('#input-note'), false);
});
