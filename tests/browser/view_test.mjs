// Headless-Chromium check of the `socnav view` page.
//
//   node tests/browser/view_test.mjs <BASE_URL> <SCREENSHOT_DIR>
//   node tests/browser/view_test.mjs --file <FILE.html> <SCREENSHOT_DIR>
//
// Uses Debian's chromium (/usr/bin/chromium, or $SOCNAV_CHROMIUM) through the playwright-core
// installed next to this script. Prints one line per check; exits 0 on success, 1 on failure.

import { createRequire } from 'node:module';
import { createHash } from 'node:crypto';
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const require = createRequire(import.meta.url);
const { chromium } = require('playwright-core');

const TIMEOUT_MS = 15000;

class CheckFailed extends Error {}

function ok(message) {
  console.log(`ok   ${message}`);
}

function check(condition, message) {
  if (!condition) throw new CheckFailed(message);
  ok(message);
}

function usage() {
  console.error('usage: node view_test.mjs <BASE_URL> <SCREENSHOT_DIR>\n' +
    '       node view_test.mjs --file <FILE.html> <SCREENSHOT_DIR>');
  process.exit(1);
}

// Everything the page must never produce: console errors or warnings, uncaught errors, failed requests.
function watchProblems(page) {
  const problems = [];
  page.on('console', (msg) => {
    if (msg.type() === 'error' || msg.type() === 'warning') problems.push(`console ${msg.type()}: ${msg.text()}`);
  });
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
  page.on('requestfailed', (req) => problems.push(`request failed: ${req.url()} (${req.failure()?.errorText})`));
  page.on('response', (res) => {
    if (res.status() >= 400) problems.push(`HTTP ${res.status()}: ${res.url()}`);
  });
  return problems;
}

const dataUrl = (page, sel) => page.$eval(sel, (c) => c.toDataURL());

// page.waitForFunction, failing with a sentence instead of a bare timeout.
async function waitFor(page, what, fn, arg) {
  try {
    await page.waitForFunction(fn, arg, { timeout: TIMEOUT_MS });
  } catch {
    throw new CheckFailed(`timed out after ${TIMEOUT_MS / 1000} s waiting for ${what}`);
  }
}

// Waits until the canvas shows the frame of the step the slider is on.
function waitFrameShown(page, sel) {
  return waitFor(page, `${sel} to show the frame of the slider's step`, (s) => {
    const c = document.querySelector(s);
    return c && c.dataset.frame !== undefined && c.dataset.frame === document.querySelector('#slider').value;
  }, sel);
}

// The compared episode may be shorter than the slider's range: it then holds its own last frame.
function waitFrameShownClamped(page, sel) {
  return waitFor(page, `${sel} to show the frame of its view's step`, (s) => {
    const c = document.querySelector(s);
    const view = c && c.closest('.view');
    if (!view || c.dataset.frame === undefined) return false;
    const label = view.querySelector('.readout dd').textContent;  // "k / last"
    return label.startsWith(`${c.dataset.frame} /`);
  }, sel);
}

// Copies the canvas into a fresh one to read its pixels, so the page's own canvas is never read back.
async function canvasPixels(page, sel) {
  return page.$eval(sel, (c) => {
    const copy = document.createElement('canvas');
    copy.width = c.width;
    copy.height = c.height;
    const ctx = copy.getContext('2d');
    ctx.drawImage(c, 0, 0);
    const data = ctx.getImageData(0, 0, c.width, c.height).data;
    let distinct = false;
    for (let i = 4; i < data.length && !distinct; i += 4) {
      distinct = data[i] !== data[0] || data[i + 1] !== data[1] || data[i + 2] !== data[2];
    }
    let b64 = '';
    const chunk = 0x8000;
    for (let i = 0; i < data.length; i += chunk) b64 += String.fromCharCode(...data.subarray(i, i + chunk));
    return { width: c.width, height: c.height, distinct, b64: btoa(b64) };
  });
}

// Checks the depth canvas is not blank and prints what a caller needs to compare it with another run.
async function checkDepthDrawn(page) {
  const pixels = await canvasPixels(page, '#depth');
  check(pixels.distinct, `depth canvas is drawn at step 0 (${pixels.width}x${pixels.height})`);
  const url = await dataUrl(page, '#depth');
  const hash = createHash('sha256').update(Buffer.from(pixels.b64, 'base64')).digest('hex');
  console.log(`info depth step 0: toDataURL length ${url.length}, pixels sha256 ${hash}`);
}

async function serverMode(page, baseUrl, shots) {
  await page.goto(baseUrl);
  await waitFor(page, 'the episode table', () => document.querySelector('#episodes tbody tr[data-id]'));
  const total = await page.$$eval('#episodes tbody tr[data-id]', (rows) => rows.length);
  check(total > 0, `table lists episodes (${total} rows; ${await page.textContent('#count')})`);
  await page.screenshot({ path: path.join(shots, 'view_table.png') });

  await page.selectOption('#f-outcome', 'collision');
  const first = await page.$('#episodes tbody tr[data-id]');
  if (!first) throw new CheckFailed('no collision episode in the table: cannot test the player on one');
  const id = await first.getAttribute('data-id');
  const outcome = await first.$eval('td.outcome', (td) => td.textContent);
  check(outcome.startsWith('collision'), `outcome filter keeps collisions only (first: ${id}, ${outcome})`);
  await first.click();
  await waitFor(page, `the player to open ${id}`, (i) => document.querySelector('#view1')?.dataset.episode === i, id);
  check(await page.$eval('#episodes tr.selected', (tr) => tr.dataset.id) === id, 'clicked row is highlighted');
  await waitFrameShown(page, '#depth');
  check(await page.$eval('#slider', (s) => s.value) === '0', 'episode opens at step 0 with its depth frame');
  await checkDepthDrawn(page);
  const depth0 = await dataUrl(page, '#depth');
  const map0 = await dataUrl(page, '#map');

  await page.click('#play');
  await page.waitForTimeout(1000);
  await page.click('#play');
  const played = Number(await page.$eval('#slider', (s) => s.value));
  check(played > 0, `play advanced to step ${played}`);
  await waitFrameShown(page, '#depth');
  check(await dataUrl(page, '#map') !== map0, 'map changed while playing');
  check(await dataUrl(page, '#depth') !== depth0, 'depth frame changed while playing');
  const depthPlayed = await dataUrl(page, '#depth');
  const mapPlayed = await dataUrl(page, '#map');

  const last = Number(await page.$eval('#slider', (s) => s.max));
  if (played < last) {
    await page.$eval('#slider', (s) => {
      s.value = s.max;
      s.dispatchEvent(new Event('input', { bubbles: true }));
    });
    await waitFrameShown(page, '#depth');
    check(await page.$eval('#slider', (s) => Number(s.value)) === last, `slider seeks to the last step (${last})`);
    check(await dataUrl(page, '#map') !== mapPlayed, 'map changed at the last step');
    check(await dataUrl(page, '#depth') !== depthPlayed, 'depth frame changed at the last step');
  } else {
    ok(`playing reached the last step (${last}) already: no seek left to check`);
  }
  check(await page.isVisible('#view1 .collision-badge'), 'collision is highlighted at the last step');

  const policies = await page.$$eval('#compare option', (opts) => opts.map((o) => o.value).filter(Boolean));
  if (policies.length > 0) {
    await page.selectOption('#compare', policies[0]);
    await waitFor(page, 'the second map', () => document.querySelector('#map2')?.offsetWidth > 0);
    await waitFrameShownClamped(page, '#depth2');
    const box = await page.$eval('#map2', (c) => [c.width, c.height]);
    check(box[0] > 0 && box[1] > 0, `comparison with ${policies[0]} shows a second map (${box[0]}x${box[1]})`);
  } else {
    ok('no comparison policy offered for this episode (skipped)');
  }
  const hash = await page.evaluate(() => location.hash);
  check(hash.includes('episode=') && hash.includes('step='), `address holds a deep link (${hash})`);
  await page.screenshot({ path: path.join(shots, 'view_player.png') });
}

async function fileMode(page, file, shots) {
  await page.goto(pathToFileURL(path.resolve(file)).href);
  await waitFor(page, 'the episode table', () => document.querySelector('#episodes tbody tr[data-id]'));
  const ids = await page.$$eval('#episodes tbody tr[data-id]', (rows) => rows.map((r) => r.dataset.id));
  check(ids.length > 0, `export lists ${ids.length} episode(s)`);
  await waitFor(page, 'the first episode to open by itself', () => document.querySelector('#view1')?.dataset.episode);
  const opened = await page.$eval('#view1', (v) => v.dataset.episode);
  check(opened === ids[0], `first episode opens by itself (${opened})`);
  await waitFrameShown(page, '#depth');
  check(await page.$eval('#slider', (s) => s.value) === '0', 'player is at step 0');
  await checkDepthDrawn(page);
  await page.screenshot({ path: path.join(shots, 'view_export.png') });
}

async function main() {
  const args = process.argv.slice(2);
  const file = args[0] === '--file' ? args[1] : null;
  const [target, shots] = file ? [file, args[2]] : [args[0], args[1]];
  if (!target || !shots) usage();
  mkdirSync(shots, { recursive: true });

  let browser = null;
  let page = null;
  let failed = null;
  let problems = [];
  try {
    browser = await chromium.launch({
      executablePath: process.env.SOCNAV_CHROMIUM || '/usr/bin/chromium',
      headless: true,
      args: ['--no-sandbox'],
    });
    page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    page.setDefaultTimeout(TIMEOUT_MS);
    problems = watchProblems(page);
    if (file) await fileMode(page, file, shots); else await serverMode(page, target, shots);
    check(problems.length === 0, problems.length === 0
      ? 'no console errors or warnings, page errors or failed requests'
      : `page reported problems:\n  ${problems.join('\n  ')}`);
  } catch (err) {
    failed = err;
    if (page) await page.screenshot({ path: path.join(shots, 'view_failure.png') }).catch(() => {});
  } finally {
    if (browser) await browser.close();
  }
  if (failed) {
    console.log(`FAIL ${failed.message || failed}`);
    if (problems.length > 0 && !(failed instanceof CheckFailed && failed.message.startsWith('page reported'))) {
      console.log(`also reported by the page:\n  ${problems.join('\n  ')}`);
    }
    process.exit(1);
  }
  console.log('PASS');
}

main();
