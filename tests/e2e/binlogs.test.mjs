// Binary robot logs dropped on the page: a ROS 2 bag in MCAP and in sqlite3 (.db3), a ROS 1 bag
// and a PX4 ULog are
// read, their channels listed with the source's names, and the x gyro's Allan deviation on
// the page (Figure 9's CSV export) is `gyroarray allan FILE --json`'s, number for number; a
// bag with several IMU topics lists them to tick; a cut MCAP gives its exact error and the
// page keeps what it had.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { ROOT, drawn, inkedPixels, launch, openPage, serve } from './harness.mjs';

let server, browser, dir;
before(async () => {
  server = await serve();
  browser = await launch();
  dir = mkdtempSync(join(tmpdir(), 'gyroarray-binlogs-'));
});
after(async () => { await browser?.close(); server?.stop(); });

const fixture = (name) => join(ROOT, 'tests/fixtures/logs', name);
const statusText = (page) => page.textContent('#data-status');
const clearStatus = (page) => page.evaluate(() => { document.querySelector('#data-status').textContent = ''; });
const settled = /Read \d+ channel|\(the results shown before are kept\)/;

async function upload(page, path) {
  await clearStatus(page);
  await page.setInputFiles('#data-file', path);
  await page.waitForFunction((re) => new RegExp(re).test(document.querySelector('#data-status').textContent), settled.source, { timeout: 60000 });
  return statusText(page);
}

async function analyseAgain(page) {
  await clearStatus(page);
  await page.click('#data-analyse');
  await page.waitForFunction((re) => new RegExp(re).test(document.querySelector('#data-status').textContent), settled.source, { timeout: 60000 });
  return statusText(page);
}

function cli(args) {
  return execFileSync('cargo', ['run', '-q', '-p', 'gyroarray-cli', '--', ...args], { cwd: ROOT, maxBuffer: 1 << 28, stdio: ['ignore', 'pipe', 'pipe'] }).toString();
}

function cliError(args) {
  try {
    cli(args);
  } catch (e) {
    return e.stderr.toString();
  }
  throw new Error(`gyroarray ${args.join(' ')} did not fail`);
}

// Figure 9's data as the page exports it (one tidy table: column, tau_s, adev, lo, hi, n;
// adev in °/h): for each curve, its τ and Allan deviation.
async function figure9(page) {
  const [download] = await Promise.all([
    page.waitForEvent('download'),
    page.click('figure[data-chart="fig9"] .exports button:text-is("CSV data")'),
  ]);
  const path = join(dir, `fig9-${Date.now()}.csv`);
  await download.saveAs(path);
  const [head, ...rows] = readFileSync(path, 'utf8').trim().split('\n').map(csvFields);
  assert.deepEqual(head, ['column', 'tau_s', 'adev', 'lo', 'hi', 'n']);
  const curves = {};
  for (const [label, tau, adev] of rows) {
    curves[label] ??= { tau: [], adev: [] };
    curves[label].tau.push(Number(tau));
    curves[label].adev.push(Number(adev));
  }
  return curves;
}

// One CSV line's fields (RFC 4180 quotes: a name may hold a comma).
function csvFields(line) {
  const out = [];
  let field = '', quoted = false;
  for (let i = 0; i < line.length; i++) {
    const c = line[i];
    if (quoted) {
      if (c === '"' && line[i + 1] === '"') { field += '"'; i++; } else if (c === '"') quoted = false; else field += c;
    } else if (c === '"') quoted = true;
    else if (c === ',') { out.push(field); field = ''; } else field += c;
  }
  out.push(field);
  return out;
}

const channelLabels = (page) => page.$$eval('#data-channels label', (ls) => ls.map((l) => l.textContent.trim()));

async function sameAllan(page, file, name, extra = []) {
  const curves = await figure9(page);
  assert.ok(curves[name], `Figure 9 has ${name}: ${Object.keys(curves).join(' | ')}`);
  const ours = JSON.parse(cli(['allan', file, '--json', ...extra])).channels[name];
  assert.ok(ours, `the CLI reports ${name}`);
  assert.deepEqual(curves[name].tau, ours.tau_s);
  // The page draws °/h; the CLI prints °/s: the page's numbers are the CLI's times 3600, bit
  // for bit (the same multiplication).
  assert.deepEqual(curves[name].adev, ours.adev.map((v) => v * 3600));
  assert.ok(ours.adev.length >= 5, `${ours.adev.length} τ`);
}

test('a ROS 2 bag in MCAP with two IMU topics lists them to tick; /imu0 is then read, its channels named after it, its x gyro\'s Allan deviation the CLI\'s', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await drawn(page, '#fig9', { timeout: 60000 });
  const before = await page.textContent('table[data-result="noise-terms"]');
  const file = fixture('rosbags_ros2_static_two_imus.mcap');
  const status = await upload(page, file);
  // The core's own message, as the CLI prints it but in the page's words for what to do
  // (the CLI's flag, the page's list), then what to do on the page.
  const message = cliError(['allan', file]).trim().replace(/^gyroarray: \S+: /, '');
  const [said, flag] = message.split(/ \((?=--topic )/);
  assert.match(said, /^MCAP: 2 IMU topics: .*; choose one or more$/);
  assert.ok(flag, message);
  assert.ok(status.startsWith(`rosbags_ros2_static_two_imus.mcap: ${said} (`), status);
  assert.doesNotMatch(status, /--[a-z]/);
  assert.ok(status.endsWith('). Tick the IMU topics to read above and analyse again (the results shown before are kept).'), status);
  const topics = await page.$$eval('#data-topics label', (ls) => ls.map((l) => [l.textContent.trim(), l.querySelector('input').checked]));
  assert.deepEqual(topics, [['/imu0 (2,000 messages)', false], ['/imu1 (2,000 messages)', false]]);
  assert.equal(await page.textContent('table[data-result="noise-terms"]'), before);
  // Nothing ticked: said so, nothing read.
  assert.match(await analyseAgain(page), /tick at least one IMU topic/);
  await page.check('#data-topics input[value="/imu0"]');
  assert.match(await analyseAgain(page), /Read 3 channels/);
  const labels = await channelLabels(page);
  assert.ok(labels.some((l) => /^1 \/imu0:x \(rad\/s, format; analysed\)/.test(l)), labels.join(' | '));
  assert.ok(labels.some((l) => /^\d+ \/imu0:linear_acceleration\.x/.test(l)), labels.join(' | '));
  assert.ok(!labels.some((l) => /^\d+ \/imu1:/.test(l)), labels.join(' | '));
  assert.match(await page.textContent('table[data-result="data-summary"]'), /MCAP/);
  await sameAllan(page, file, '/imu0:x', ['--topic', '/imu0']);
  // Both ticked: the channels of both topics are listed.
  await page.check('#data-topics input[value="/imu1"]');
  assert.match(await analyseAgain(page), /Read \d+ channels?|cannot be paired/);
  assert.ok((await channelLabels(page)).some((l) => /^\d+ \/imu1:x/.test(l)));
  assert.deepEqual(problems, []);
  await page.close();
});

test('a ROS 1 bag: channels named after its topic, the x gyro\'s Allan deviation the CLI\'s', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await drawn(page, '#fig9', { timeout: 60000 });
  const file = fixture('rosbags_ros1_static.bag');
  assert.match(await upload(page, file), /Read 3 channels/);
  const labels = await channelLabels(page);
  assert.ok(labels.some((l) => /^1 \/imu0:x \(rad\/s, format; analysed\)/.test(l)), labels.join(' | '));
  assert.equal(await page.$$eval('#data-topics label', (ls) => ls.length), 0);
  assert.match(await page.textContent('table[data-result="data-summary"]'), /ROS 1 bag/);
  await sameAllan(page, file, '/imu0:x');
  assert.deepEqual(problems, []);
  await page.close();
});

test('a PX4 ULog: sensor_combined:gyro_rad[0] and the sensor_gyro instances listed, the x gyro\'s Allan deviation as the CLI\'s', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await drawn(page, '#fig9', { timeout: 60000 });
  const file = fixture('px4_sample_log_small.ulg');
  assert.match(await upload(page, file), /Read \d+ channels?/);
  const labels = await channelLabels(page);
  assert.ok(labels.some((l) => l.startsWith('1 sensor_combined:gyro_rad[0] (rad/s, format; analysed)')), labels.join(' | '));
  assert.ok(labels.some((l) => /^\d+ sensor_gyro\[0\]:x \(rad\/s/.test(l)), labels.join(' | '));
  assert.match(await page.textContent('table[data-result="data-summary"]'), /ULog/);
  await sameAllan(page, file, 'sensor_combined:gyro_rad[0]');
  assert.deepEqual(problems, []);
  await page.close();
});

test('a cut MCAP gives the CLI\'s exact error and the page keeps what it had loaded', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await drawn(page, '#fig9', { timeout: 60000 });
  const good = fixture('rosbags_ros1_static.bag');
  assert.match(await upload(page, good), /Read 3 channel/);
  const zstd = readFileSync(fixture('rosbags_ros2_static_two_imus.mcap'));
  const table = await page.textContent('table[data-result="noise-terms"]');
  const summary = await page.textContent('table[data-result="data-summary"]');
  const pixels = await inkedPixels(page, '#fig9');
  const cut = join(dir, 'cut.mcap');
  writeFileSync(cut, zstd.subarray(0, Math.floor(zstd.length * 0.6)));
  const status = await upload(page, cut);
  const message = cliError(['allan', cut]).trim().replace(/^gyroarray: \S+: /, '');
  assert.equal(status, `cut.mcap: ${message} (the results shown before are kept).`);
  assert.match(message, /MCAP/);
  assert.equal(await page.textContent('table[data-result="noise-terms"]'), table);
  assert.equal(await page.textContent('table[data-result="data-summary"]'), summary);
  assert.equal(await inkedPixels(page, '#fig9'), pixels);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a ROS 2 bag in sqlite3 (.db3, written by rosbags) is read in the page as in the CLI: its channels named after the topic, its x gyro\'s Allan deviation the CLI\'s', async () => {
  const { page, problems } = await openPage(browser.context, server.url);
  await drawn(page, '#fig9', { timeout: 60000 });
  const file = fixture('rosbags_ros2_v8.db3');
  assert.match(await upload(page, file), /Read 3 channels/);
  const labels = await channelLabels(page);
  assert.ok(labels.some((l) => /^1 \/imu\/data:x \(rad\/s, format; analysed\)/.test(l)), labels.join(' | '));
  assert.match(await page.textContent('table[data-result="data-summary"]'), /ROS 2 bag \(sqlite3 \.db3\)/);
  await sameAllan(page, file, '/imu/data:x');
  assert.deepEqual(problems, []);
});
