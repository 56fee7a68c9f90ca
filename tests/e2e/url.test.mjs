// The URL carries every section's state: a link made after editing section 4 and the Monte
// Carlo reopens them as they were (with section 1's fields and so its preset), and the
// Figure 4 button says when it replaces the user's ρ list.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { pageForFile, shots } from './harness.mjs';

let page, browser;
pageForFile({ chart: '#fig9', ready: (s) => ({ page, browser } = s) });

test('section 4\'s ρ list, largest N and M, the Monte Carlo runs and the preset come back from the URL', async () => {
  await page.selectOption('#preset', 'table1-rho0.2');
  await page.waitForFunction(() => /analysed them in/.test(document.querySelector('#sim-status').textContent) && new URLSearchParams(location.search).get('rrw_correlation') === '0.2', null, { timeout: 60000 });
  await page.fill('#t-rhos', '-0.05, 0.2');
  await page.fill('#t-nmax', '12');
  await page.fill('#t-m', '20');
  await page.fill('#mc-runs', '7');
  const url = await page.evaluate(() => location.href);
  const fresh = await browser.context.newPage();
  await fresh.goto(url);
  await fresh.waitForSelector('body[data-ready="true"]');
  assert.equal(await fresh.inputValue('#t-rhos'), '-0.05, 0.2');
  assert.equal(await fresh.inputValue('#t-nmax'), '12');
  assert.equal(await fresh.inputValue('#t-m'), '20');
  assert.equal(await fresh.inputValue('#mc-runs'), '7');
  assert.equal(await fresh.inputValue('#preset'), 'table1-rho0.2');
  // Section 4 answers for the restored M and section 1's N = 8, ρ from eq. 27.
  assert.equal(Number(await fresh.getAttribute('#theory-answer', 'data-rho')), (8 / 20 - 1) / 7);
  // Figure 4 is drawn for the restored list: its table has one row per ρ.
  assert.equal(await fresh.$$eval('table[data-result="fig4"] tbody tr', (r) => r.length), 2);
  // The run of the restored link does not drop the other sections' parameters.
  await fresh.waitForFunction(() => /analysed them in/.test(document.querySelector('#sim-status').textContent), null, { timeout: 60000 });
  assert.equal(new URL(fresh.url()).searchParams.get('page.m'), '20');
  assert.equal(await fresh.textContent('#sim-status').then((t) => /Not run/.test(t)), false);
  await shots(fresh, '#theory', 'url-restored-theory');
  await fresh.close();
});

test('the Figure 4 button says it replaced the user\'s ρ list', async () => {
  await page.fill('#t-rhos', '0.5');
  await page.click('[data-preset="fig4"]');
  await page.waitForFunction(() => /drawn in section 4/.test(document.querySelector('#paper-status').textContent));
  assert.match(await page.textContent('#paper-status'), /replaced yours \(ρ 0\.5; largest N 12\)/);
  assert.equal(new URL(page.url()).searchParams.get('page.rhos'), '-0.1, -0.05, 0, 0.1, 0.3');
});
