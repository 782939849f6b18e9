// A headless Debian chromium driven over the DevTools protocol through a pipe
// (--remote-debugging-pipe: no WebSocket, no npm packages, any Node from 18 on), for the page
// tests: open a tab, navigate, evaluate, click, take screenshots. A test fails (exit 1) with a
// message on stderr, and after 90 s whatever it is waiting for.
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

export async function openBrowser(outdir) {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'settler-chromium-'));
  const browser = spawn('/usr/bin/chromium', [
    '--headless=new', '--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-extensions',
    '--remote-debugging-pipe', `--user-data-dir=${profile}`, '--window-size=1200,1000',
    'about:blank'], { stdio: ['ignore', 'ignore', 'ignore', 'pipe', 'pipe'] });
  const cleanup = () => {
    browser.removeAllListeners('exit');
    try { browser.kill('SIGKILL'); } catch {}
    try { fs.rmSync(profile, { recursive: true, force: true }); } catch {}
  };
  const fail = (msg) => { console.error('e2e: ' + msg); cleanup(); process.exit(1); };
  setTimeout(() => fail('timed out after 90 s'), 90000).unref();
  browser.on('exit', (code) => fail(`chromium exited (${code})`));

  // Messages are JSON, each ended by a NUL byte: commands on fd 3, replies and events on fd 4.
  let nextId = 1, buffer = '', session;
  const pending = new Map(), waiters = [];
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
  const send = (method, params = {}) => new Promise((resolve, reject) => {
    const id = nextId++;
    pending.set(id, { resolve, reject });
    const msg = { id, method, params };
    if (session && !method.startsWith('Target.')) msg.sessionId = session;
    browser.stdio[3].write(JSON.stringify(msg) + '\0');
  });
  const next = (method) => new Promise((resolve) => waiters.push({ method, resolve }));
  const page = {
    send, next, fail,
    done() { cleanup(); process.exit(0); },
    async evaluate(expression) {
      return (await send('Runtime.evaluate', { expression, returnByValue: true })).result.value;
    },
    async screenshot(name) {
      const { data } = await send('Page.captureScreenshot', { format: 'png' });
      fs.writeFileSync(path.join(outdir, name), Buffer.from(data, 'base64'));
    },
    async navigate(url) {
      const loaded = next('Page.loadEventFired');
      await send('Page.navigate', { url });
      await loaded;
    },
    // A real click: the mouse pressed and released at (x, y); resolves when the page it opens
    // has loaded.
    async clickAndLoad(x, y) {
      const loaded = next('Page.loadEventFired');
      for (const type of ['mouseMoved', 'mousePressed', 'mouseReleased'])
        await send('Input.dispatchMouseEvent', { type, x, y, button: 'left', clickCount: 1 });
      await loaded;
    },
    sleep: (ms) => new Promise((r) => setTimeout(r, ms)),
  };
  const { targetId } = await send('Target.createTarget', { url: 'about:blank' });
  session = (await send('Target.attachToTarget', { targetId, flatten: true })).sessionId;
  await send('Page.enable');
  await send('Runtime.enable');
  return page;
}
