# A composite GitHub Action: set up Python, install ggstab, run check or sweep with
# annotations on the TOML lines responsible and the report on the job's summary page.
# Inputs reach the scripts as environment variables, never pasted into them (a file
# name cannot inject shell code).
name: ggstab
description: Gravity-gradient stability of spacecraft configs, annotated on pull requests.
branding:
  icon: globe
  color: blue

inputs:
  command:
    description: "check (spacecraft configs) or sweep (one sweep spec)."
    default: check
  files:
    description: >-
      Whitespace-separated paths or globs (** included) of the configs to check, or
      the one sweep spec. A pattern that matches nothing is an error.
    required: true
  format:
    description: "Output format on the log: github (annotations), table, json, markdown or csv."
    default: github
  baseline:
    description: >-
      An earlier JSON output to compare with (--baseline). A path that does not
      exist (no artifact yet) is skipped with a warning.
    default: ""
  max-margin-drop:
    description: "With a baseline: fail when a margin fell by more than this, or a verdict got worse."
    default: ""
  min-margin:
    description: "check: fail a stable body closer than this to a stability boundary."
    default: ""
  json:
    description: >-
      Also write the JSON output here (check: the --format json document; sweep: the
      --summary), e.g. to upload as the next run's baseline.
    default: ""
  args:
    description: "More arguments for ggstab, whitespace-separated."
    default: ""
  python-version:
    description: "Python to set up."
    default: "3.11"
  ggstab:
    description: >-
      What pip installs: a requirement (ggstab==1.0.0) or a path; empty: this
      action's own checkout.
    default: ""

runs:
  using: composite
  steps:
    - uses: actions/setup-python@v5
      with:
        python-version: ${{ inputs.python-version }}

    - name: Install ggstab
      shell: bash
      env:
        GGSTAB_REQUIREMENT: ${{ inputs.ggstab }}
        GGSTAB_ACTION_PATH: ${{ github.action_path }}
      run: |
        set -euo pipefail
        python -m pip install --disable-pip-version-check --quiet "${GGSTAB_REQUIREMENT:-$GGSTAB_ACTION_PATH}"

    - name: Run ggstab
      shell: bash
      env:
        GGSTAB_COMMAND: ${{ inputs.command }}
        GGSTAB_FILES: ${{ inputs.files }}
        GGSTAB_FORMAT: ${{ inputs.format }}
        GGSTAB_BASELINE: ${{ inputs.baseline }}
        GGSTAB_MAX_MARGIN_DROP: ${{ inputs.max-margin-drop }}
        GGSTAB_MIN_MARGIN: ${{ inputs.min-margin }}
        GGSTAB_JSON: ${{ inputs.json }}
        GGSTAB_ARGS: ${{ inputs.args }}
      run: |
        set -euo pipefail
        shopt -s globstar nullglob
        # Workflow-command data escaping (%, CR, LF): an input cannot end the command.
        esc() { local m=${1//%/%25}; m=${m//$'\r'/%0D}; printf '%s' "${m//$'\n'/%0A}"; }
        fail() { echo "::error title=ggstab action::$(esc "$1")"; exit 2; }

        # Split on whitespace, then expand each pattern; no match is an error, not nothing.
        # The file names go after "--" below: a file named --output=x.toml is a file.
        files=()
        set -f
        for pattern in $GGSTAB_FILES; do
          set +f
          matches=($pattern)
          set -f
          [ "${#matches[@]}" -gt 0 ] || fail "no file matches $pattern"
          files+=("${matches[@]}")
        done
        extra=($GGSTAB_ARGS)
        set +f
        [ "${#files[@]}" -gt 0 ] || fail "the files input is empty"
        # The JSON output must not overwrite the baseline (read below) or an input.
        if [ -n "$GGSTAB_JSON" ]; then
          json_path=$(realpath -m -- "$GGSTAB_JSON")
          for other in "$GGSTAB_BASELINE" "${files[@]}"; do
            [ -z "$other" ] || [ "$(realpath -m -- "$other")" != "$json_path" ] \
              || fail "the json output names an input or the baseline"
          done
        fi

        gates=()
        if [ -n "$GGSTAB_BASELINE" ]; then
          if [ -e "$GGSTAB_BASELINE" ]; then
            gates+=(--baseline "$GGSTAB_BASELINE")
            [ -z "$GGSTAB_MAX_MARGIN_DROP" ] || gates+=(--max-margin-drop "$GGSTAB_MAX_MARGIN_DROP")
          else
            echo "::warning title=ggstab action::$(esc "baseline $GGSTAB_BASELINE not found: nothing to compare with")"
          fi
        fi

        case "$GGSTAB_COMMAND" in
          check)
            [ -z "$GGSTAB_MIN_MARGIN" ] || gates+=(--min-margin "$GGSTAB_MIN_MARGIN")
            if [ -n "$GGSTAB_JSON" ]; then
              # The document for the next run's baseline; findings are reported below.
              GITHUB_STEP_SUMMARY= ggstab check "${gates[@]}" "${extra[@]}" \
                --format json --output "$GGSTAB_JSON" --exit-zero -- "${files[@]}" || [ "$?" -eq 2 ]
            fi
            exec ggstab check --format "$GGSTAB_FORMAT" "${gates[@]}" "${extra[@]}" -- "${files[@]}"
            ;;
          sweep)
            [ "${#files[@]}" -eq 1 ] || fail "sweep takes one spec; files gave ${#files[@]}"
            [ -z "$GGSTAB_MIN_MARGIN" ] || fail "min-margin is for check; a sweep states its requirement"
            [ -z "$GGSTAB_JSON" ] || gates+=(--summary "$GGSTAB_JSON")
            exec ggstab sweep --quiet --format "$GGSTAB_FORMAT" "${gates[@]}" "${extra[@]}" -- "${files[0]}"
            ;;
          *)
            fail "command must be check or sweep, got $GGSTAB_COMMAND"
            ;;
        esac
