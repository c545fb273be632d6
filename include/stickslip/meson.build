# The generated public header: the version macros (ss_version.h.in).
ss_version_parts = meson.project_version().split('.')
ss_version_conf = configuration_data()
ss_version_conf.set('SS_VERSION_MAJOR', ss_version_parts[0])
ss_version_conf.set('SS_VERSION_MINOR', ss_version_parts[1])
ss_version_conf.set('SS_VERSION_PATCH', ss_version_parts[2])
ss_version_conf.set('SS_VERSION_STRING', meson.project_version())
ss_version_conf.set('SS_VERSION_NUMBER', ss_version_parts[0].to_int() * 1000000
                    + ss_version_parts[1].to_int() * 1000 + ss_version_parts[2].to_int())
ss_version_conf.set('SS_ABI_VERSION', ss_abi_version)
ss_version_h = configure_file(input: 'ss_version.h.in', output: 'ss_version.h',
  configuration: ss_version_conf,
  install: true, install_dir: get_option('includedir') / 'stickslip')
