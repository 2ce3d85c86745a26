// Frame rate of an `armgym view` page in headless Chromium, in real time (the tests use
// virtual time, which says nothing about speed): opens PAGE#fps=SECONDS&play=1, where the page
// counts requestAnimationFrame callbacks while playing, and prints its report's `fps`.
//
//   node --experimental-websocket crates/view/tools/fps.mjs PAGE.html [SECONDS] [EPISODE]
//
// ARMGYM_FPS_WINDOW=W,H sets the window size (default 1000,700).
// Uses the DevTools protocol over Chromium's --remote-debugging-port (Node 20's WebSocket).
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync, realpathSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const [page, seconds = '5', episode = '0'] = process.argv.slice(2);
if (!page) {
  console.error('usage: node --experimental-websocket fps.mjs PAGE.html [SECONDS] [EPISODE]');
  process.exit(2);
}
const profile = mkdtempSync(join(tmpdir(), 'armgym-fps-'));
const url = `file://${realpathSync(page)}#ep=${episode}&t=0&fps=${seconds}`;
const chrome = spawn(process.env.ARMGYM_CHROMIUM || 'chromium', [
  '--headless', '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
  '--hide-scrollbars', '--no-first-run', `--window-size=${process.env.ARMGYM_FPS_WINDOW || '1000,700'}`,
  '--remote-debugging-port=0',
  `--user-data-dir=${profile}`, url,
], { stdio: ['ignore', 'ignore', 'pipe'] });
const wsUrl = await new Promise((ok, no) => {
  let err = '';
  chrome.stderr.on('data', (d) => {
    err += d;
    const m = err.match(/DevTools listening on (ws:\/\/\S+)/);
    if (m) ok(m[1]);
  });
  chrome.on('exit', () => no(new Error('chromium exited: ' + err)));
});
const ws = new WebSocket(wsUrl);
await new Promise((ok) => ws.addEventListener('open', ok));
let id = 0;
const waiting = new Map();
ws.addEventListener('message', (ev) => {
  const msg = JSON.parse(ev.data);
  if (msg.id && waiting.has(msg.id)) {
    waiting.get(msg.id)(msg);
    waiting.delete(msg.id);
  }
});
function send(method, params = {}, sessionId) {
  const n = ++id;
  ws.send(JSON.stringify({ id: n, method, params, sessionId }));
  return new Promise((ok) => waiting.set(n, ok));
}
const targets = (await send('Target.getTargets')).result.targetInfos;
const target = targets.find((t) => t.type === 'page');
const { sessionId } = (await send('Target.attachToTarget', { targetId: target.targetId, flatten: true })).result;
const deadline = Date.now() + (parseFloat(seconds) + 60) * 1000;
let result = null;
while (Date.now() < deadline) {
  await new Promise((ok) => setTimeout(ok, 500));
  const r = await send('Runtime.evaluate', {
    expression: "document.getElementById('armgym-report').textContent", returnByValue: true,
  }, sessionId);
  const text = r.result && r.result.result && r.result.result.value;
  if (text) {
    const rep = JSON.parse(text);
    if (rep.fps) {
      result = { fps: rep.fps, frames_per_episode: rep.frames, episode: Number(episode), dof: null };
      const dof = await send('Runtime.evaluate', {
        expression: 'window.armgymView.episodes[0].joints[0].length', returnByValue: true,
      }, sessionId);
      result.dof = dof.result.result.value;
      break;
    }
  }
}
if (result) console.log(JSON.stringify(result));
else console.error('no fps report before the deadline');
const exited = new Promise((ok) => chrome.on('exit', ok));
chrome.kill();
await exited;
try {
  rmSync(profile, { recursive: true, force: true });
} catch (e) {
  console.error(`could not remove ${profile}: ${e.message}`);
}
process.exit(result ? 0 : 1);
