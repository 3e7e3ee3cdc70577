# Import WiLoR's per-frame output: <demo>/<root>/<frame>.pkl = pickle of wilor_mini's predict() list.
name: wilor_import
root: wilor
