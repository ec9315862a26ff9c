// Drives fcs_bridge's dashboard in Debian's chromium (headless, playwright-core; it never
// downloads a browser) and prints one JSON report on stdout. tests/dashboard/test_dashboard.py
// runs it inside the set's network namespace and checks the report.
//
//   node dashboard.mjs --url URL --shot FILE [--watch-s 3] [--fps-s 5] [--kill-pidfile FILE]
//
//  1. loads URL; waits for #conn-state to be open; 3 s (--watch-s) after the load reads the node
//     table (tr[data-node][data-state]) and the φ readout (#phi-readout: the degrees it shows
//     and the header of the fcs/plant/truth sample they come from) in one go; a screenshot;
//  2. window.fcsStats over --fps-s seconds: frames drawn and messages received per second;
//  3. with --kill-pidfile: SIGKILLs the bridge named there (fcs_launch --respawn starts it
//     again), then follows #conn-state until the page is connected again, and reads whether
//     data flows (messages, a newer φ sample, the nodes RUNNING).
import { chromium } from 'playwright-core';
import { readFileSync } from 'node:fs';

const args = { 'watch-s': '3', 'fps-s': '5', 'shot-after-s': '0' };
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const report = { errors: [], expected_console: [] };
let bridgeDown = false;  // after the kill: Chromium logs each refused reconnect as a console error

// Chromium on a machine without a network: no sandbox (root), no GPU, no connections
// of its own (background networking, updates, sync): it reaches the page and nothing else.
const FLAGS = ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--disable-dev-shm-usage'];

async function snapshot(page) {
  return page.evaluate(() => {
    const phi = document.getElementById('phi-readout');
    return {
      t_ms: performance.now(),
      conn: document.getElementById('conn-state').dataset.state,
      connText: document.getElementById('conn-state').textContent,
      nodes: Object.fromEntries([...document.querySelectorAll('#nodes tr[data-node]')]
        .map((tr) => [tr.dataset.node, tr.dataset.state])),
      phi: { text: phi.textContent, seq: phi.dataset.seq, step: phi.dataset.step, stampNs: phi.dataset.stampNs },
      stats: JSON.parse(JSON.stringify(window.fcsStats)),
      events: [...document.querySelectorAll('#events li')].map((li) => li.textContent).slice(0, 20),
    };
  });
}

async function waitFor(page, what, fn, arg, timeoutMs) {
  const t = Date.now();
  try {
    await page.waitForFunction(fn, arg, { timeout: timeoutMs, polling: 20 });
  } catch (e) {
    throw new Error(`${what}: not within ${timeoutMs} ms (${e.message.split('\n')[0]})`);
  }
  return Date.now() - t;
}

const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: FLAGS, timeout: 30000 });
try {
  const page = await browser.newPage({ viewport: { width: 1680, height: 1000 } });
  page.on('pageerror', (e) => report.errors.push('pageerror: ' + e.message));
  page.on('console', (m) => {
    if (m.type() !== 'error') return;
    if (bridgeDown && /^WebSocket connection to .* failed: .*ERR_CONNECTION_REFUSED/.test(m.text())) {
      report.expected_console.push(m.text());
    } else {
      report.errors.push('console: ' + m.text());
    }
  });
  page.on('response', (r) => { if (r.status() >= 400) report.errors.push(`HTTP ${r.status()}: ${r.url()}`); });
  page.on('requestfailed', (r) => report.errors.push(`requestfailed: ${r.url()} ${r.failure()?.errorText}`));
  const t0 = Date.now();
  const resp = await page.goto(args.url, { waitUntil: 'load', timeout: 15000 });
  report.http_status = resp.status();
  report.dygraph_loaded = await page.evaluate(() => typeof Dygraph === 'function');
  report.open_ms = await waitFor(page, 'the page connected', () =>
    document.getElementById('conn-state').dataset.state === 'open', null, 10000);

  // 1. what the page shows 3 s after the load
  await sleep(Math.max(0, Number(args['watch-s']) * 1000 - (Date.now() - t0)));
  report.at_watch = await snapshot(page);
  report.at_watch.since_load_ms = Date.now() - t0;
  if (Number(args['shot-after-s']) > 0) await sleep(Number(args['shot-after-s']) * 1000);
  await page.screenshot({ path: args.shot, fullPage: true });

  // 2. the frame rate at the set's input rate
  const a = await snapshot(page);
  await sleep(Number(args['fps-s']) * 1000);
  const b = await snapshot(page);
  const s = (b.t_ms - a.t_ms) / 1000;
  report.fps = {
    seconds: s,
    draws_per_s: (b.stats.framesDrawn - a.stats.framesDrawn) / s,
    raf_per_s: (b.stats.rafTicks - a.stats.rafTicks) / s,
    draw_ms_mean: (b.stats.drawMsTotal - a.stats.drawMsTotal) / Math.max(1, b.stats.framesDrawn - a.stats.framesDrawn),
    draw_ms_max: b.stats.drawMsMax,
    messages_per_s: (b.stats.messages - a.stats.messages) / s,
    truth_per_s: ((b.stats.perTopic['fcs/plant/truth'] || 0) - (a.stats.perTopic['fcs/plant/truth'] || 0)) / s,
    per_topic_per_s: Object.fromEntries(Object.keys(b.stats.perTopic).map((k) =>
      [k, (b.stats.perTopic[k] - (a.stats.perTopic[k] || 0)) / s])),
  };

  // 3. the bridge killed and started again: the page reconnects by itself
  if (args['kill-pidfile']) {
    const pid = Number(readFileSync(args['kill-pidfile'], 'utf8').trim());
    const cmd = readFileSync(`/proc/${pid}/cmdline`, 'utf8').split('\0')[0];
    if (!cmd.endsWith('/fcs_bridge')) throw new Error(`pid ${pid} of ${args['kill-pidfile']} runs ${cmd}, not fcs_bridge`);
    const before = await snapshot(page);
    const tKill = Date.now();
    bridgeDown = true;
    process.kill(pid, 'SIGKILL');
    report.killed_pid = pid;
    report.closed_ms = await waitFor(page, 'the page saw the connection close', () =>
      document.getElementById('conn-state').dataset.state !== 'open', null, 5000);
    const down = await snapshot(page);
    report.reopened_ms = await waitFor(page, 'the page reconnected', () =>
      document.getElementById('conn-state').dataset.state === 'open', null, 20000) + report.closed_ms;
    const reopened = await snapshot(page);
    bridgeDown = false;
    await waitFor(page, 'samples again after the reconnect', (n) => window.fcsStats.messages > n + 200,
      reopened.stats.messages, 10000);
    // fcs/health: every node reports again at 10 Hz, once the new bridge has discovered them all
    // (its discovery takes longer on a loaded machine: wait for it rather than a fixed time).
    let healthMs = null;
    try {
      healthMs = await waitFor(page, 'every node RUNNING again', () => {
        const rows = [...document.querySelectorAll('#nodes tr[data-node]')];
        return rows.length > 0 && rows.every((tr) => tr.dataset.state === 'RUNNING');
      }, null, 10000);
    } catch (e) {
      report.errors.push('driver: ' + e.message);
    }
    const after = await snapshot(page);
    after.health_ms = healthMs;
    report.restart = { before, down, reopened, after, since_kill_ms: Date.now() - tKill };
  }
} catch (e) {
  report.errors.push('driver: ' + e.message);
} finally {
  await browser.close();
}
process.stdout.write(JSON.stringify(report) + '\n');
