// The fcs live view: fcs_bridge's JSON channels over the Foxglove WebSocket protocol, drawn
// with Debian's dygraphs. No build step, nothing from the internet.
//
// Data flow: every binary MessageData frame is JSON.parse'd (the bridge converts each sample
// with the generated field tables: the keys fcs_echo --json prints) and put into the charts'
// buffers (one row per BUCKET_MS of sample time, the latest sample of each series in it);
// nothing is drawn on arrival. A requestAnimationFrame loop redraws what changed at most
// every DRAW_MIN_MS (<= 20 Hz), whatever the input rate. Closed sockets are reopened with a
// back-off of at most MAX_BACKOFF_MS.
//
// Test hooks (tests/dashboard): #conn-state[data-state], #phi-readout[data-seq, data-step,
// data-stamp-ns] (the header of the fcs/plant/truth sample whose φ it shows), the node
// table's rows tr[data-node][data-state], and window.fcsStats (frames drawn, messages).
'use strict';

(function () {
  const WINDOW_S = 30;        // the charts' window of sample time
  const BUCKET_MS = 50;       // one chart row per 50 ms of sample time (20 rows/s of 200 Hz input)
  const DRAW_MIN_MS = 50;     // at most 20 redraws a second
  const TABLE_MIN_MS = 200;   // the node table: 5 Hz is plenty to read
  const LOST_MS = 400;        // a node without a report for 4 of its 10 Hz reports is LOST (as fcs_top)
  const MAX_BACKOFF_MS = 1000;
  const FIRST_BACKOFF_MS = 125;
  const SILENT_MS = 5000;     // an open socket that brings nothing for this long is reopened
  const MAX_EVENTS = 200;
  const DEG = 180 / Math.PI;

  // ---- what is drawn: each chart's series, each series a topic's field --------------------
  const T = {
    truth: 'fcs/plant/truth', measured: 'fcs/sensors/measured', estimate: 'fcs/estimate',
    reference: 'fcs/reference', command: 'fcs/actuators/command', status: 'fcs/controller/status',
    health: 'fcs/health',
  };
  const REF = { color: '#777777', strokePattern: [6, 3] };
  const CMD = { color: '#1f5fd6' };
  const TRUE = { color: '#111111' };
  const MEAS = { color: '#e89a3c', strokeWidth: 0.8 };
  const EST = { color: '#d62728' };

  const CHARTS = [
    { id: 'chart-phi', title: 'roll φ', unit: 'deg', series: [
      ['y_r', T.reference, 'phi_rad', DEG, REF], ['y_c', T.status, 'y_c[0]', DEG, CMD],
      ['measured', T.measured, 'phi_rad', DEG, MEAS], ['truth', T.truth, 'x[6]', DEG, TRUE]] },
    { id: 'chart-alpha', title: 'angle of attack α', unit: 'deg', series: [
      ['y_r', T.reference, 'alpha_rad', DEG, REF], ['y_c', T.status, 'y_c[1]', DEG, CMD],
      ['truth', T.truth, 'alpha_rad', DEG, TRUE]] },  // (its noisy measurement: the EKF row)
    { id: 'chart-beta', title: 'sideslip β', unit: 'deg', series: [
      ['y_r', T.reference, 'beta_rad', DEG, REF], ['y_c', T.status, 'y_c[2]', DEG, CMD],
      ['truth', T.truth, 'beta_rad', DEG, TRUE]] },
  ];
  ['aileron', 'elevator', 'rudder'].forEach((name, i) => CHARTS.push({
    id: 'chart-' + name, title: name, unit: 'deg', series: [
      ['commanded', T.command, `delta_cmd_rad[${i}]`, DEG, CMD],
      ['servo (measured)', T.measured, `servo_rad[${i}]`, DEG, MEAS],
      ['deflection (truth)', T.truth, `surface_rad[${i}]`, DEG, TRUE]],
  }));
  [['alpha', 'α', 'alpha_rad', 'alpha_rad', 'deg'], ['beta', 'β', 'beta_rad', 'beta_rad', 'deg'],
   ['p', 'p', 'p_radps', 'x[9]', 'deg/s'], ['q', 'q', 'q_radps', 'x[10]', 'deg/s'],
   ['r', 'r', 'r_radps', 'x[11]', 'deg/s']].forEach(([key, sym, meas, truth, unit], i) => CHARTS.push({
    id: 'chart-ekf-' + key, title: 'EKF ' + sym, unit, small: true, series: [
      ['measured', T.measured, meas, DEG, MEAS], ['estimate', T.estimate, `x_hat[${i}]`, DEG, EST],
      ['truth', T.truth, truth, DEG, TRUE]],
  }));

  // ---- state ------------------------------------------------------------------------------
  const stats = {
    messages: 0,          // MessageData frames received (every topic)
    bytes: 0,
    perTopic: {},
    framesDrawn: 0,       // redraws of the charts
    drawMsTotal: 0,       // time spent in them
    drawMsMax: 0,
    rafTicks: 0,          // animation frames the browser offered
    connects: 0,          // sockets that opened
    closes: 0,
    statusMessages: 0,
    lastMessageAt: 0,     // performance.now() of the latest frame
    setTimeNs: null,      // the latest time (0x02) message, as a decimal string
    parseErrors: 0,
  };
  window.fcsStats = stats;

  const byTopic = new Map();  // topic -> [{chart, index, field, scale}]
  const charts = CHARTS.map((c) => {
    const chart = { ...c, rows: [], buckets: [], dirty: false, graph: null, div: document.getElementById(c.id) };
    c.series.forEach(([, topic, field, scale], index) => {
      if (!byTopic.has(topic)) byTopic.set(topic, []);
      byTopic.get(topic).push({ chart, index, field, scale });
    });
    return chart;
  });
  const wanted = new Set([...byTopic.keys(), T.health, T.status, T.command]);

  // x is the sample time in s: header.sample_stamp_ns, the time since the run started in the
  // shipped sets (the plant's, a replay's); a source that stamps the wall clock (ns since the
  // epoch) is shown from its first sample on.
  let t0Ns = null;
  let newestBucket = -Infinity;
  let newestNs = -Infinity;
  const nodes = new Map();    // node name -> {health, at (performance.now())}
  const modes = new Map();    // controller strength (2 primary, 1 standby) -> mode
  const latest = { phi: null, alpha: null, beta: null, phiRef: null, mode: null };
  const el = (id) => document.getElementById(id);
  const connEl = el('conn-state');

  // ---- the charts' buffers ----------------------------------------------------------------
  function sampleTimeNs(obj, frameTsNs) {
    const s = obj['header.sample_stamp_ns'];
    return typeof s === 'number' ? s : Number(frameTsNs);
  }

  function put(chart, index, tNs, value) {
    if (t0Ns === null || tNs < newestNs - 5e9) resetTime(tNs);  // the first sample, or a new run's clock
    if (tNs > newestNs) newestNs = tNs;
    const bucket = Math.floor((tNs - t0Ns) / (BUCKET_MS * 1e6));
    const { rows, buckets } = chart;
    let at = buckets.length - 1;
    if (at < 0 || bucket > buckets[at]) {
      const row = new Array(chart.series.length + 1).fill(null);
      row[0] = bucket * BUCKET_MS / 1000;
      rows.push(row);
      buckets.push(bucket);
      at = rows.length - 1;
      const keep = bucket - Math.ceil(WINDOW_S * 1000 / BUCKET_MS);
      let drop = 0;
      while (drop < buckets.length && buckets[drop] < keep) drop++;
      if (drop) { rows.splice(0, drop); buckets.splice(0, drop); at -= drop; }
    } else {
      while (at >= 0 && buckets[at] > bucket) at--;
      if (at < 0 || buckets[at] !== bucket) return;  // older than the window's rows: not drawn
    }
    rows[at][index + 1] = value;
    chart.dirty = true;
    if (bucket > newestBucket) newestBucket = bucket;
  }

  function resetTime(tNs) {
    t0Ns = tNs > 1e17 ? tNs : 0;
    newestBucket = -Infinity;
    newestNs = -Infinity;
    for (const c of charts) { c.rows.length = 0; c.buckets.length = 0; c.dirty = true; }
  }

  // ---- the messages -----------------------------------------------------------------------
  const STAMP_RE = /"header\.stamp_ns":(\d+)/;  // (u64: JSON.parse would round it to a double)

  function onSample(topic, text, frameTsNs) {
    let obj;
    try {
      obj = JSON.parse(text);
    } catch (e) {
      stats.parseErrors++;
      return;
    }
    const tNs = sampleTimeNs(obj, frameTsNs);
    const targets = byTopic.get(topic);
    if (targets) {
      for (const { chart, index, field, scale } of targets) {
        const v = obj[field];
        if (typeof v === 'number') put(chart, index, tNs, v * scale);
      }
    }
    switch (topic) {
      case T.truth: {
        const m = STAMP_RE.exec(text);
        latest.phi = { deg: obj['x[6]'] * DEG, seq: obj['header.seq'], step: obj['header.step'],
          stamp: m ? m[1] : '', source: 'truth' };
        latest.alpha = obj.alpha_rad * DEG;
        latest.beta = obj.beta_rad * DEG;
        break;
      }
      case T.measured:
        if (!latest.phi || latest.phi.source !== 'truth') {  // a set without a plant: the measurement
          const m = STAMP_RE.exec(text);
          latest.phi = { deg: obj.phi_rad * DEG, seq: obj['header.seq'], step: obj['header.step'],
            stamp: m ? m[1] : '', source: 'measured' };
          latest.alpha = obj.alpha_rad * DEG;
          latest.beta = obj.beta_rad * DEG;
        }
        break;
      case T.reference:
        latest.phiRef = obj.phi_rad * DEG;
        break;
      case T.status:
      case T.command: {
        const strength = obj['header.strength'];
        const mode = String(obj.mode || '').replace(/^MODE_/, '');
        if (strength >= 2 || !modes.has(2)) latest.mode = mode;
        if (topic === T.status) {
          const prev = modes.get(strength);
          modes.set(strength, mode);
          if (prev !== undefined && prev !== mode) event(1, `controller mode ${prev} -> ${mode} (seen on the page)`);
        }
        break;
      }
      case T.health:
        if (typeof obj.node === 'string' && obj.node) nodes.set(obj.node, { h: obj, at: performance.now() });
        break;
      default:
        break;
    }
  }

  // ---- the socket -------------------------------------------------------------------------
  let ws = null;
  let backoff = FIRST_BACKOFF_MS;
  let reconnectTimer = null;
  let failures = 0;             // attempts in a row that did not open
  let silentCloses = 0;         // connections closed in a row for silence (a set that stopped)
  let channels = new Map();     // channel id -> topic (the current connection's advertise)
  let subs = new Map();         // subscription id -> topic
  let nextSubId = 1;
  const decoder = new TextDecoder();

  function socketUrl() {
    const params = new URLSearchParams(location.search);
    const scheme = location.protocol === 'https:' ? 'wss:' : 'ws:';
    let url = `${scheme}//${location.host}/?encoding=json`;
    if (params.get('token')) url += '&token=' + encodeURIComponent(params.get('token'));
    return url;
  }

  function setConn(state, text) {
    connEl.dataset.state = state;
    connEl.textContent = text;
  }

  function connect() {
    reconnectTimer = null;
    channels = new Map();
    subs = new Map();
    setConn('connecting', 'connecting to ' + location.host);
    let sock;
    try {
      sock = new WebSocket(socketUrl(), ['foxglove.websocket.v1']);
    } catch (e) {
      scheduleReconnect('cannot open: ' + e.message);
      return;
    }
    ws = sock;
    sock.binaryType = 'arraybuffer';
    sock.onopen = () => {
      if (ws !== sock) return;
      stats.connects++;
      backoff = FIRST_BACKOFF_MS;
      failures = 0;
      stats.lastMessageAt = performance.now();
      setConn('open', 'connected');
      if (silentCloses === 0) {
        event(0, `connected to ${location.host}` + (stats.connects > 1 ? ` (connection ${stats.connects})` : ''));
      }
    };
    sock.onmessage = (ev) => { if (ws === sock) onFrame(sock, ev.data); };
    sock.onerror = () => {};  // onclose follows
    sock.onclose = (ev) => {
      if (ws !== sock) return;
      ws = null;
      stats.closes++;
      scheduleReconnect(`connection closed (code ${ev.code}${ev.reason ? ': ' + ev.reason : ''})`);
    };
  }

  function scheduleReconnect(why) {
    if (reconnectTimer) return;
    const delay = backoff;
    backoff = Math.min(MAX_BACKOFF_MS, backoff * 2);
    failures++;
    setConn('reconnecting', `${why}; reconnecting in ${(delay / 1000).toFixed(2)} s` +
      (failures > 1 ? ` (attempt ${failures})` : ''));
    // (the list says when a connection is lost, not every attempt of a bridge that is down)
    if (failures === 1 || failures % 60 === 0) event(1, `${why}; reconnecting every ${MAX_BACKOFF_MS / 1000} s at most`);
    reconnectTimer = setTimeout(connect, delay);
  }

  function onFrame(sock, data) {
    stats.lastMessageAt = performance.now();
    if (typeof data === 'string') {
      let msg;
      try {
        msg = JSON.parse(data);
      } catch (e) {
        stats.parseErrors++;
        return;
      }
      onOp(sock, msg);
      return;
    }
    const view = new DataView(data);
    if (view.byteLength < 1) return;
    const op = view.getUint8(0);
    if (op === 0x01 && view.byteLength >= 13) {
      const topic = subs.get(view.getUint32(1, true));
      if (!topic) return;
      silentCloses = 0;
      stats.messages++;
      stats.bytes += view.byteLength;
      stats.perTopic[topic] = (stats.perTopic[topic] || 0) + 1;
      onSample(topic, decoder.decode(new Uint8Array(data, 13)), view.getBigUint64(5, true));
    } else if (op === 0x02 && view.byteLength >= 9) {
      stats.setTimeNs = view.getBigUint64(1, true).toString();
    }
  }

  function onOp(sock, msg) {
    switch (msg.op) {
      case 'serverInfo':
        el('server-name').textContent = msg.name || '';
        break;
      case 'advertise': {
        const subscriptions = [];
        for (const c of msg.channels || []) {
          if (c.encoding !== 'json' || !wanted.has(c.topic)) continue;
          channels.set(c.id, c.topic);
          const id = nextSubId++;
          subs.set(id, c.topic);
          subscriptions.push({ id, channelId: c.id });
        }
        if (subscriptions.length) sock.send(JSON.stringify({ op: 'subscribe', subscriptions }));
        break;
      }
      case 'unadvertise':
        for (const id of msg.channelIds || []) {
          const topic = channels.get(id);
          channels.delete(id);
          for (const [sid, t] of subs) if (t === topic) subs.delete(sid);
        }
        break;
      case 'status':
        stats.statusMessages++;
        event(msg.level, String(msg.message));
        break;
      default:
        break;
    }
  }

  // An open socket that brings nothing (a stopped bridge whose kernel keeps the connection):
  // reopen it.
  setInterval(() => {
    if (ws && ws.readyState === WebSocket.OPEN && performance.now() - stats.lastMessageAt > SILENT_MS) {
      // (said once: a bridge whose set stopped stays silent, and the page keeps trying)
      if (++silentCloses === 1) event(1, `nothing received for ${SILENT_MS / 1000} s: reconnecting until data comes`);
      const sock = ws;
      ws = null;
      sock.close();
      if (silentCloses === 1) scheduleReconnect('silent connection');
      else {
        setConn('reconnecting', `nothing received for ${SILENT_MS / 1000} s; reconnecting (attempt ${silentCloses})`);
        reconnectTimer = setTimeout(connect, MAX_BACKOFF_MS);
      }
    }
  }, 1000);

  // ---- the event list ---------------------------------------------------------------------
  const eventsEl = el('events');
  function event(level, text) {
    const li = document.createElement('li');
    li.dataset.level = String(level);
    const time = document.createElement('time');
    time.textContent = new Date().toISOString().slice(11, 23);
    li.append(time, ' ', text);
    eventsEl.prepend(li);
    while (eventsEl.childElementCount > MAX_EVENTS) eventsEl.lastElementChild.remove();
  }

  // ---- drawing ----------------------------------------------------------------------------
  // Each chart's title and legend are the page's own HTML, made once: dygraphs' own title and
  // 'always' legend are rebuilt at every redraw, which at 20 Hz and 11 charts costs more than
  // the lines. Hovering a chart shows the values (dygraphs' legend on mouse-over).
  function makeHead(c) {
    const head = document.createElement('div');
    head.className = 'chart-head';
    const title = document.createElement('b');
    title.textContent = c.title;
    head.append(title, ` (${c.unit}) `);
    for (const [label, , , , style] of c.series) {
      const key = document.createElement('span');
      key.className = 'key';
      key.style.setProperty('--key-color', style.color);
      if (style.strokePattern) key.classList.add('dashed');
      key.textContent = label;
      head.append(key);
    }
    const box = document.createElement('div');  // (one cell of the row's grid: the head above the chart)
    c.div.replaceWith(box);
    box.append(head, c.div);
  }
  charts.forEach(makeHead);

  function makeGraph(c, range) {
    const series = {};
    c.series.forEach(([label, , , , style]) => { series[label] = style; });
    return new Dygraph(c.div, c.rows, {
      labels: ['t (s)', ...c.series.map((s) => s[0])],
      series,
      connectSeparatedPoints: true,
      legend: 'onmouseover',
      labelsSeparateLines: false,
      labelsKMB: false,
      strokeWidth: 1.2,
      drawPoints: false,
      animatedZooms: false,
      interactionModel: {},   // a live view: no zoom by drag
      axes: { x: { valueFormatter: (x) => x.toFixed(2) + ' s', pixelsPerLabel: 60 },
              y: { valueFormatter: (y) => (y === null ? '-' : y.toFixed(2)), pixelsPerLabel: 28,
                   axisLabelWidth: 40 } },
      rightGap: 4,
      dateWindow: range,
    });
  }

  function drawCharts() {
    const xMax = newestBucket * BUCKET_MS / 1000;
    const firsts = charts.filter((c) => c.rows.length).map((c) => c.rows[0][0]);
    const xMin = firsts.length ? Math.min(...firsts) : 0;
    const range = [Math.max(xMin, xMax - WINDOW_S), Math.max(xMax, xMin + 1)];
    if (typeof Dygraph === 'undefined') return;
    for (const c of charts) {
      if (!c.dirty || c.rows.length < 2) continue;
      c.dirty = false;
      if (!c.graph) c.graph = makeGraph(c, range);
      else c.graph.updateOptions({ file: c.rows, dateWindow: range });
    }
  }

  const fmt = (v, digits) => (typeof v === 'number' && Number.isFinite(v) ? v.toFixed(digits) : '-');
  const phiEl = el('phi-readout');

  function drawReadouts() {
    if (latest.phi) {
      phiEl.textContent = fmt(latest.phi.deg, 2);
      phiEl.dataset.seq = String(latest.phi.seq);
      phiEl.dataset.step = String(latest.phi.step);
      phiEl.dataset.stampNs = latest.phi.stamp;
      el('phi-source').textContent = latest.phi.source === 'truth' ? 'fcs/plant/truth' : 'fcs/sensors/measured';
    }
    el('alpha-readout').textContent = fmt(latest.alpha, 2);
    el('beta-readout').textContent = fmt(latest.beta, 2);
    el('phi-ref-readout').textContent = fmt(latest.phiRef, 2);
    el('mode-readout').textContent = latest.mode || '-';
    if (stats.setTimeNs) {
      const s = Number(BigInt(stats.setTimeNs) / 1000000n) / 1000;
      el('set-time').textContent = s > 1e9 ? new Date(s * 1000).toISOString().slice(11, 23) : s.toFixed(2) + ' s';
    }
  }

  const tbody = document.querySelector('#nodes tbody');
  const rowsByNode = new Map();

  function modeOf(name) {
    if (!name.startsWith('fcs_controller_node')) return '-';
    const m = modes.get(name.endsWith('_standby') ? 1 : 2);
    return m || '-';
  }

  function drawTable(now) {
    const names = [...nodes.keys()].sort();
    names.forEach((name, i) => {
      const { h, at } = nodes.get(name);
      const age = now - at;
      const state = age > LOST_MS ? 'LOST' : String(h.state || '').replace(/^NODE_/, '');
      const cells = [name, state, h.period_mean_s > 0 ? (1 / h.period_mean_s).toFixed(1) : '-', modeOf(name),
        fmt(h.lateness_max_s * 1000, 2), String(h.overruns), String(h.stale_inputs), String(h.rejected_samples),
        age > 99000 ? '>99s' : String(Math.round(age))];
      let tr = rowsByNode.get(name);
      if (!tr) {
        tr = document.createElement('tr');
        tr.dataset.node = name;
        for (let k = 0; k < cells.length; k++) tr.appendChild(document.createElement('td'));
        rowsByNode.set(name, tr);
      }
      if (tbody.children[i] !== tr) tbody.insertBefore(tr, tbody.children[i] || null);
      tr.dataset.state = state;
      cells.forEach((text, k) => { if (tr.cells[k].textContent !== text) tr.cells[k].textContent = text; });
    });
  }

  let nextDraw = 0;  // the redraws' grid: one every DRAW_MIN_MS at most, on average exactly
  let lastTable = 0;
  let rateAt = performance.now();
  let rateMessages = 0;
  let rateFrames = 0;

  function frame(now) {
    stats.rafTicks++;
    if (now >= nextDraw - 1) {  // (1 ms of slack: a 60 Hz display's frames come 16.7 ms apart, jittered)
      // on the grid while the frames keep up; a frame that came late starts it anew (no burst)
      nextDraw = now - nextDraw > DRAW_MIN_MS ? now + DRAW_MIN_MS : nextDraw + DRAW_MIN_MS;
      const t = performance.now();
      drawCharts();
      drawReadouts();
      if (now - lastTable >= TABLE_MIN_MS) { lastTable = now; drawTable(performance.now()); }
      const ms = performance.now() - t;
      stats.framesDrawn++;
      stats.drawMsTotal += ms;
      if (ms > stats.drawMsMax) stats.drawMsMax = ms;
    }
    if (now - rateAt >= 1000) {
      const s = (now - rateAt) / 1000;
      el('msg-rate').textContent = Math.round((stats.messages - rateMessages) / s);
      el('draw-rate').textContent = ((stats.framesDrawn - rateFrames) / s).toFixed(1);
      rateAt = now;
      rateMessages = stats.messages;
      rateFrames = stats.framesDrawn;
    }
    requestAnimationFrame(frame);
  }

  if (typeof Dygraph === 'undefined') event(2, 'dygraphs did not load from /js/dygraph.min.js: no charts');
  connect();
  requestAnimationFrame(frame);
}());
