#include "dashboard/dashboard_page.hpp"

namespace gaitcast::dashboard {

// One panel per subject, created when the subject first appears in an /events frame; the
// token (if any) is taken from the page's own query string.
const char* const kDashboardPage = R"HTML(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>gaitcast live view</title>
<style>
body{font-family:sans-serif;margin:10px;background:#f4f5f7;color:#222}
h1{font-size:18px;margin:0 0 6px 0}
#status{font-size:12px;color:#555;margin-bottom:6px}
#services span{display:inline-block;margin:0 6px 6px 0;padding:3px 7px;border-radius:4px;font-size:12px;background:#ddd}
.ok{background:#bfe5bf!important}.degraded,.starting{background:#f5e0a0!important}.failed,.stale{background:#f2b8b8!important}
#panels{display:flex;flex-wrap:wrap;gap:10px}
.panel{background:#fff;border:1px solid #ccc;border-radius:6px;padding:8px;width:720px}
.panel h2{font-size:15px;margin:0 0 4px 0}
.badge{display:inline-block;font-size:11px;padding:2px 6px;border-radius:3px;margin-right:4px;background:#ddd}
table{border-collapse:collapse;font-size:12px;margin:4px 0}
td,th{padding:2px 6px;border-bottom:1px solid #eee;text-align:right}
.bar{display:inline-block;width:90px;height:9px;background:#eee;vertical-align:middle}
.bar i{display:block;height:9px;background:#4a7fd0}
.charts{display:flex;gap:6px}.charts div{width:355px;height:190px}
.sensed{font-size:11px;color:#444}
</style></head><body>
<h1>gaitcast live view</h1>
<div id="status">connecting to /events ...</div>
<div id="services"></div>
<div id="panels"></div>
<script src="chart.js"></script>
<script>
const tokenQ = new URLSearchParams(location.search).get('token');
const q = tokenQ ? ('?token=' + encodeURIComponent(tokenQ)) : '';
const panels = {};
const colors = ['#1f77b4', '#d62728', '#2ca02c'];
const joints = ['hip', 'knee', 'ankle'];
function fmt(v, d) { return (v === undefined || v === null) ? '-' : Number(v).toFixed(d); }
function makeChart(canvas, title) {
  const ds = [];
  joints.forEach((j, k) => {
    ds.push({label: j + ' measured', data: [], borderColor: colors[k], borderWidth: 2, pointRadius: 0});
    ds.push({label: j + ' predicted', data: [], borderColor: colors[k], borderDash: [5, 3], borderWidth: 1.5, pointRadius: 0});
    ds.push({label: '', data: [], borderWidth: 0, pointRadius: 0, fill: '+1', backgroundColor: colors[k] + '33'});
    ds.push({label: '', data: [], borderWidth: 0, pointRadius: 0, fill: false});
  });
  return new Chart(canvas, {type: 'line', data: {datasets: ds}, options: {
    animation: false, responsive: true, maintainAspectRatio: false, parsing: false, normalized: true,
    plugins: {title: {display: true, text: title}, legend: {labels: {boxWidth: 10, font: {size: 9},
      filter: it => it.text !== ''}}},
    scales: {x: {type: 'linear', min: -1, max: 1, title: {display: true, text: 's (0 = latest estimate)'}},
             y: {title: {display: true, text: 'deg'}}}}});
}
function panelFor(id) {
  if (panels[id]) return panels[id];
  const el = document.createElement('section');
  el.className = 'panel'; el.dataset.subject = id;
  el.innerHTML = '<h2>' + id + '</h2><div class="badges"></div><table class="legs"></table>' +
    '<div class="charts"><div><canvas></canvas></div><div><canvas></canvas></div></div><div class="sensed"></div>';
  document.getElementById('panels').appendChild(el);
  const cv = el.querySelectorAll('canvas');
  panels[id] = {el: el, charts: [makeChart(cv[0], 'left leg: measured, predicted +-2 sigma'),
                                 makeChart(cv[1], 'right leg: measured, predicted +-2 sigma')]};
  return panels[id];
}
function legRows(p) {
  let h = '<tr><th>leg</th><th>phase</th><th></th>';
  ['IC', 'FF', 'HO', 'TO'].forEach(e => h += '<th>next ' + e + ' (s, &plusmn;&sigma;)</th>');
  h += '</tr>';
  p.legs.forEach((l, i) => {
    const ph = l.phase === undefined ? 0 : l.phase;
    const sd = p.state ? p.state.phase_std[i] : 0;
    h += '<tr><td>' + l.name + '</td><td class="phase">' + fmt(l.phase, 3) + ' &plusmn;' + fmt(sd, 3) +
         '</td><td><span class="bar"><i style="width:' + (ph * 100).toFixed(0) + '%"></i></span></td>';
    ['IC', 'FF', 'HO', 'TO'].forEach(e => {
      const ev = l.events ? l.events[e] : null;
      h += '<td class="countdown">' + (ev && ev.available ? fmt(ev.time_to_next_s, 3) + ' &plusmn;' + fmt(ev.std_s, 3) : '-') + '</td>';
    });
    h += '</tr>';
  });
  return h;
}
function badges(p) {
  const s = p.state;
  if (!s) return '<span class="badge stale">no gait_state yet</span>';
  const age = p.age_s.gait_state;
  return '<span class="badge ' + (s.mode === 'tracking' ? 'ok' : 'starting') + '">' + s.mode + '</span>' +
    '<span class="badge ' + (s.locked ? 'ok' : 'degraded') + '">' + (s.locked ? 'locked' : 'not locked') + '</span>' +
    '<span class="badge ' + (s.conforming ? 'ok' : 'failed') + '">' + (s.conforming ? 'conforming' : 'not conforming') +
    ' (NIS/dof ' + fmt(s.nis_window_per_dof, 2) + ')</span>' +
    (s.bridging_gap ? '<span class="badge degraded">bridging gap</span>' : '') +
    (s.model_match ? '' : '<span class="badge failed">other model</span>') +
    '<span class="badge ' + (age < 0.5 ? 'ok' : 'stale') + '">age ' + fmt(age * 1000, 0) + ' ms</span>' +
    '<span class="badge">' + fmt(s.v_hz, 2) + ' strides/s</span>';
}
function updateCharts(P, p) {
  P.charts.forEach((ch, leg) => {
    joints.forEach((j, k) => {
      const c = leg * 3 + k, ds = ch.data.datasets;
      ds[4 * k].data = p.measured.t_s.map((t, i) => ({x: t, y: p.measured.deg[c][i]}));
      const pr = p.predicted;
      ds[4 * k + 1].data = pr ? pr.t_s.map((t, i) => ({x: t, y: pr.deg[c][i]})) : [];
      ds[4 * k + 2].data = pr ? pr.t_s.map((t, i) => ({x: t, y: pr.deg[c][i] + 2 * pr.std_deg[c][i]})) : [];
      ds[4 * k + 3].data = pr ? pr.t_s.map((t, i) => ({x: t, y: pr.deg[c][i] - 2 * pr.std_deg[c][i]})) : [];
    });
    ch.update('none');
  });
}
let frames = 0, firstMs = 0;
function render(d) {
  const nowMs = performance.now();
  if (frames++ === 0) firstMs = nowMs;
  const hz = frames > 1 ? (frames - 1) * 1000 / (nowMs - firstMs) : 0;
  document.getElementById('status').textContent = 'live: ' + d.subjects.length + ' subject(s), frame ' + frames +
    ', ' + hz.toFixed(1) + ' Hz';
  document.getElementById('services').innerHTML = d.services.map(s => '<span class="' +
    (s.age_s > 3 ? 'stale' : s.health) + '">' + s.service + '/' + s.instance + ': ' + s.health +
    (s.age_s > 3 ? ' (silent ' + fmt(s.age_s, 0) + ' s)' : '') + ', ' + s.subjects + ' subj, p99 ' +
    fmt(s.latency_p99_ms, 2) + ' ms</span>').join('');
  d.subjects.forEach(p => {
    const P = panelFor(p.id);
    P.el.dataset.live = '1';
    P.el.dataset.frames = String(frames);
    P.el.querySelector('.badges').innerHTML = badges(p);
    P.el.querySelector('.legs').innerHTML = legRows(p);
    P.el.querySelector('.sensed').textContent = p.sensed.length ? 'foot sensor: ' + p.sensed.map(e =>
      e.leg + ' ' + e.event + ' ' + fmt(-e.age_s, 2) + ' s').join(', ') : 'no foot-sensor events';
    updateCharts(P, p);
  });
}
const es = new EventSource('events' + q);
es.onmessage = m => render(JSON.parse(m.data));
es.onerror = () => { document.getElementById('status').textContent = 'connection lost, retrying ...'; };
</script></body></html>
)HTML";

}  // namespace gaitcast::dashboard
