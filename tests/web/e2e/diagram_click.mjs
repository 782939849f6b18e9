// End-to-end check of the pages in a real browser (Debian's chromium, headless), driven over
// the DevTools protocol through a pipe (--remote-debugging-pipe: no WebSocket, no npm
// packages, any Node from 18 on): the diagram page draws every point, a real mouse click on one
// opens its job page, and that page shows its plots. Screenshots of both pages go to OUTDIR.
//   node diagram_click.mjs URL OUTDIR POINTS
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

const [url, outdir, expectedPoints] = process.argv.slice(2);
const fail = (msg) => { console.error('e2e: ' + msg); cleanup(); process.exit(1); };
setTimeout(() => fail('timed out after 90 s'), 90000).unref();

const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'settler-chromium-'));
const browser = spawn('/usr/bin/chromium', [
  '--headless=new', '--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-extensions',
  '--remote-debugging-pipe', `--user-data-dir=${profile}`, '--window-size=1200,1000',
  'about:blank'], { stdio: ['ignore', 'ignore', 'ignore', 'pipe', 'pipe'] });
browser.on('exit', (code) => fail(`chromium exited (${code})`));
function cleanup() {
  browser.removeAllListeners('exit');
  try { browser.kill('SIGKILL'); } catch {}
  try { fs.rmSync(profile, { recursive: true, force: true }); } catch {}
}

// Messages are JSON, each ended by a NUL byte: commands on fd 3, replies and events on fd 4.
let nextId = 1;
const pending = new Map();
const waiters = [];
let buffer = '';
browser.stdio[4].on('data', (chunk) => {
  buffer += chunk.toString('utf8');
  let end;
  while ((end = buffer.indexOf('\0')) >= 0) {
    const msg = JSON.parse(buffer.slice(0, end));
    buffer = buffer.slice(end + 1);
    if (msg.id && pending.has(msg.id)) {
      const { resolve, reject } = pending.get(msg.id);
      pending.delete(msg.id);
      msg.error ? reject(new Error(JSON.stringify(msg.error))) : resolve(msg.result);
    } else if (msg.method) {
      for (const w of waiters.splice(0)) w.method === msg.method ? w.resolve(msg) : waiters.push(w);
    }
  }
});
let session;
const send = (method, params = {}) => new Promise((resolve, reject) => {
  const id = nextId++;
  pending.set(id, { resolve, reject });
  const msg = { id, method, params };
  if (session && !method.startsWith('Target.')) msg.sessionId = session;
  browser.stdio[3].write(JSON.stringify(msg) + '\0');
});
const next = (method) => new Promise((resolve) => waiters.push({ method, resolve }));
const evaluate = async (expression) =>
  (await send('Runtime.evaluate', { expression, returnByValue: true })).result.value;
async function screenshot(name) {
  const { data } = await send('Page.captureScreenshot', { format: 'png' });
  fs.writeFileSync(path.join(outdir, name), Buffer.from(data, 'base64'));
}

const { targetId } = await send('Target.createTarget', { url: 'about:blank' });
session = (await send('Target.attachToTarget', { targetId, flatten: true })).sessionId;
await send('Page.enable');
await send('Runtime.enable');
let loaded = next('Page.loadEventFired');
await send('Page.navigate', { url });
await loaded;
const drawn = await evaluate("document.querySelectorAll('svg.settler-diagram a.point').length");
if (drawn !== 2 * Number(expectedPoints))
  fail(`the diagram drew ${drawn} markers, expected ${2 * expectedPoints} (every point in both panels)`);
await screenshot('diagram.png');

// A real click: the mouse pressed and released over the first labelled point of panel (a).
const box = await evaluate(`(() => {
  const a = document.querySelector('svg.settler-diagram a.point[data-panel="0"]');
  const r = a.getBoundingClientRect();
  return { x: r.left + r.width / 2, y: r.top + r.height / 2, job: a.dataset.job };
})()`);
loaded = next('Page.loadEventFired');
for (const type of ['mouseMoved', 'mousePressed', 'mouseReleased'])
  await send('Input.dispatchMouseEvent', { type, x: box.x, y: box.y, button: 'left', clickCount: 1 });
await loaded;
const where = await evaluate('location.pathname');
if (where !== `/jobs/${box.job}`) fail(`the click led to ${where}, expected /jobs/${box.job}`);
const plots = await evaluate("document.querySelectorAll('svg.settler-plot').length");
const lines = await evaluate("document.querySelectorAll('svg.settler-plot path.series').length");
if (plots < 5 || lines < 5) fail(`the job page shows ${plots} plots with ${lines} lines`);
await screenshot('job.png');
console.log(JSON.stringify({ markers: drawn, clicked_job: Number(box.job), page: where, plots, lines }));
cleanup();
process.exit(0);
