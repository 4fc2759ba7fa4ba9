# Gates merges on cfcert: every parameter set under params/ must be
# certified, and every certificate under proofs/ must still check.
# Copy to .github/workflows/cfcert-gate.yml and adjust the paths.
name: cfcert gate
on: [pull_request, push]
jobs:
  certify:
    runs-on: ubuntu-latest
    container: debian:bookworm
    steps:
      - uses: actions/checkout@v4
      - name: Build cfcert
        run: |
          apt-get update && apt-get install -y git
          git clone https://example.org/cfcert.git /opt/cfcert
          /opt/cfcert/scripts/build.sh
      - name: Certify every parameter set
        run: |
          mkdir -p out/reports out/certificates out/traces
          /opt/cfcert/build/cfcert certify params/*.json --time-limit 60 \
            --junit out/cfcert.xml --json out/reports --certificate out/certificates --traces out/traces
      - name: Check the committed certificates
        if: always()
        run: |
          for d in proofs/*/; do
            /opt/cfcert/build/cfcert check "$d/certificate.json" --spec "$d/spec.json"
          done
      - name: Keep the reports
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: cfcert
          path: out/
      - name: Show the verdicts
        if: always()
        uses: mikepenz/action-junit-report@v4
        with:
          report_paths: out/cfcert.xml
